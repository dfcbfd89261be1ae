num_timesteps: 20000
steps_per_second: 12.5
wall_seconds_this_session: 1596.8
