num_timesteps: 301056
steps_per_second: 136.3
wall_seconds_this_session: 2208.2
