num_timesteps: 58951
steps_per_second: 34.9
wall_seconds_this_session: 1689.1
