num_timesteps: 45000
steps_per_second: 25.5
wall_seconds_this_session: 1763.2
