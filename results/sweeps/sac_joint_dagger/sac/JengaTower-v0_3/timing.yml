num_timesteps: 140827
steps_per_second: 42.0
wall_seconds_this_session: 3351.4
