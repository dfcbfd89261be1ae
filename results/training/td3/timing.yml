num_timesteps: 20000
steps_per_second: 22.3
wall_seconds_this_session: 897.1
