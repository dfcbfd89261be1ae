num_timesteps: 301056
steps_per_second: 171.3
wall_seconds_this_session: 1757.2
