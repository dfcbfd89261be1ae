num_timesteps: 301056
steps_per_second: 173.5
wall_seconds_this_session: 1735.0
