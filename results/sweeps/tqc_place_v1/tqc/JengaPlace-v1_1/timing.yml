num_timesteps: 30000
steps_per_second: 20.5
wall_seconds_this_session: 1464.8
