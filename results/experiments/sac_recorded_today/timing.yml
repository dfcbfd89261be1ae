num_timesteps: 0
steps_per_second: 0.0
wall_seconds_this_session: 0.0
