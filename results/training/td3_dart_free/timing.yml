num_timesteps: 6121
steps_per_second: 48.0
wall_seconds_this_session: 127.5
