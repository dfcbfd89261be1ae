num_timesteps: 186304
steps_per_second: 73.3
wall_seconds_this_session: 2542.0
