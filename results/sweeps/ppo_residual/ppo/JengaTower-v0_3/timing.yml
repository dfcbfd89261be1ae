num_timesteps: 151552
steps_per_second: 216.1
wall_seconds_this_session: 701.4
