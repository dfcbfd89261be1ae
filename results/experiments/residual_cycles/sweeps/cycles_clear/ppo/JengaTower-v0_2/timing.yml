num_timesteps: 301056
steps_per_second: 167.2
wall_seconds_this_session: 1801.1
