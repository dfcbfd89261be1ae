num_timesteps: 260145
steps_per_second: 77.7
wall_seconds_this_session: 3349.5
