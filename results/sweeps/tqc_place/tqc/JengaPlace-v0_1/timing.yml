num_timesteps: 50000
steps_per_second: 15.2
wall_seconds_this_session: 3288.0
