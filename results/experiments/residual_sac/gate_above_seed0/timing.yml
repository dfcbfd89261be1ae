num_timesteps: 301056
steps_per_second: 187.1
wall_seconds_this_session: 1608.8
