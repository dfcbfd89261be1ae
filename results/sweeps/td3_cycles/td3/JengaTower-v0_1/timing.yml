num_timesteps: 20000
steps_per_second: 13.6
wall_seconds_this_session: 1467.4
