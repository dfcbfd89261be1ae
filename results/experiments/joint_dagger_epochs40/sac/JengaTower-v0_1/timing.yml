num_timesteps: 178334
steps_per_second: 60.0
wall_seconds_this_session: 2971.0
