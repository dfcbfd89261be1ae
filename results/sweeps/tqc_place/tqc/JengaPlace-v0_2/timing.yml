num_timesteps: 50000
steps_per_second: 15.5
wall_seconds_this_session: 3218.6
