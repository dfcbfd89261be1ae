num_timesteps: 180224
steps_per_second: 188.8
wall_seconds_this_session: 954.8
