num_timesteps: 45000
steps_per_second: 21.0
wall_seconds_this_session: 2143.3
