num_timesteps: 45000
steps_per_second: 20.3
wall_seconds_this_session: 2214.9
