num_timesteps: 5538
steps_per_second: 31.5
wall_seconds_this_session: 175.9
