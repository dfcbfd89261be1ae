num_timesteps: 151552
steps_per_second: 202.1
wall_seconds_this_session: 749.9
