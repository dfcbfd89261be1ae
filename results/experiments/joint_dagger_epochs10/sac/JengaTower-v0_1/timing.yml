num_timesteps: 173656
steps_per_second: 68.7
wall_seconds_this_session: 2528.1
