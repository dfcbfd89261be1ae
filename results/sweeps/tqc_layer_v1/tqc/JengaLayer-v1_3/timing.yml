num_timesteps: 30000
steps_per_second: 18.1
wall_seconds_this_session: 1659.2
