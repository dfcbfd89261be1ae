num_timesteps: 30000
steps_per_second: 16.8
wall_seconds_this_session: 1787.1
