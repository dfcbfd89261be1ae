num_timesteps: 301056
steps_per_second: 142.9
wall_seconds_this_session: 2106.0
