num_timesteps: 30000
steps_per_second: 18.9
wall_seconds_this_session: 1589.8
