num_timesteps: 24000
steps_per_second: 15.5
wall_seconds_this_session: 1552.0
