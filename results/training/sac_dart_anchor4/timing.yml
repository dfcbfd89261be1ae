num_timesteps: 14050
steps_per_second: 15.9
wall_seconds_this_session: 883.2
