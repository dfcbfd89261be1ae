num_timesteps: 136325
steps_per_second: 62.1
wall_seconds_this_session: 2196.9
