num_timesteps: 301056
steps_per_second: 173.0
wall_seconds_this_session: 1740.1
