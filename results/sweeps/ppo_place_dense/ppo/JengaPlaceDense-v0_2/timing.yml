num_timesteps: 180224
steps_per_second: 105.0
wall_seconds_this_session: 1716.7
