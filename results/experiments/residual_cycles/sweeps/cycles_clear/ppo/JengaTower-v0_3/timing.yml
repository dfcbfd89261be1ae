num_timesteps: 301056
steps_per_second: 162.1
wall_seconds_this_session: 1857.7
