num_timesteps: 11244
steps_per_second: 10.1
wall_seconds_this_session: 1117.4
