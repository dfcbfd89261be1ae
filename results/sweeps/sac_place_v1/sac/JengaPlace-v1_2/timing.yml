num_timesteps: 45000
steps_per_second: 19.0
wall_seconds_this_session: 2371.2
