num_timesteps: 169526
steps_per_second: 45.7
wall_seconds_this_session: 3709.8
