num_timesteps: 180224
steps_per_second: 186.3
wall_seconds_this_session: 967.6
