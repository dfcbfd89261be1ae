num_timesteps: 281905
steps_per_second: 85.2
wall_seconds_this_session: 3308.1
