num_timesteps: 45000
steps_per_second: 26.7
wall_seconds_this_session: 1683.3
