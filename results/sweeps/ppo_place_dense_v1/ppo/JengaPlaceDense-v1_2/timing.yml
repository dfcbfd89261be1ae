num_timesteps: 180224
steps_per_second: 183.0
wall_seconds_this_session: 984.8
