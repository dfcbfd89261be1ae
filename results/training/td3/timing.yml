num_timesteps: 20000
steps_per_second: 19.2
wall_seconds_this_session: 1039.6
