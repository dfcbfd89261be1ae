num_timesteps: 180224
steps_per_second: 192.8
wall_seconds_this_session: 934.8
