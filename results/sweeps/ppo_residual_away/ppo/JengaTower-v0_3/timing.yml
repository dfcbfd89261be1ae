num_timesteps: 301056
steps_per_second: 167.9
wall_seconds_this_session: 1793.0
