num_timesteps: 301056
steps_per_second: 157.3
wall_seconds_this_session: 1914.1
