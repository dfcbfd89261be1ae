num_timesteps: 30000
steps_per_second: 16.0
wall_seconds_this_session: 1870.8
