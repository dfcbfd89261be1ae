num_timesteps: 180224
steps_per_second: 234.7
wall_seconds_this_session: 767.8
