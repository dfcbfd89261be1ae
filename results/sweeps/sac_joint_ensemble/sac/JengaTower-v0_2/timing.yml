num_timesteps: 123528
steps_per_second: 51.8
wall_seconds_this_session: 2384.5
