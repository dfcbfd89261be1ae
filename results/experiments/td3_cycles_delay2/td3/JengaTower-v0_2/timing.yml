num_timesteps: 20000
steps_per_second: 13.4
wall_seconds_this_session: 1491.9
