num_timesteps: 301056
steps_per_second: 150.8
wall_seconds_this_session: 1996.4
