num_timesteps: 46047
steps_per_second: 12.4
wall_seconds_this_session: 2453.2
