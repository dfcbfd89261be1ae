num_timesteps: 30000
steps_per_second: 19.8
wall_seconds_this_session: 1517.3
