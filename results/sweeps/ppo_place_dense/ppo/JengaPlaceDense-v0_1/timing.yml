num_timesteps: 180224
steps_per_second: 105.1
wall_seconds_this_session: 1714.1
