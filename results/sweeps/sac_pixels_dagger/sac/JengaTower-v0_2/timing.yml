num_timesteps: 58673
steps_per_second: 34.0
wall_seconds_this_session: 1723.6
