num_timesteps: 257281
steps_per_second: 77.5
wall_seconds_this_session: 3319.8
