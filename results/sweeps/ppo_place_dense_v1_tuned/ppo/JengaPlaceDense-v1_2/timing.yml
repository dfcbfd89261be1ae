num_timesteps: 180224
steps_per_second: 188.1
wall_seconds_this_session: 958.2
