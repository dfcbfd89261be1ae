num_timesteps: 122121
steps_per_second: 31.0
wall_seconds_this_session: 3940.0
