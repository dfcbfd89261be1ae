num_timesteps: 20000
steps_per_second: 19.5
wall_seconds_this_session: 1027.4
