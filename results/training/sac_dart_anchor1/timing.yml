num_timesteps: 20000
steps_per_second: 24.5
wall_seconds_this_session: 814.8
