num_timesteps: 40000
steps_per_second: 26.9
wall_seconds_this_session: 1488.7
