num_timesteps: 45000
steps_per_second: 25.0
wall_seconds_this_session: 1799.2
