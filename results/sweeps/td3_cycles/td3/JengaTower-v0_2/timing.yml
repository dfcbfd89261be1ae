num_timesteps: 20000
steps_per_second: 13.1
wall_seconds_this_session: 1521.6
