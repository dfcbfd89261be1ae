num_timesteps: 301056
steps_per_second: 162.7
wall_seconds_this_session: 1850.2
