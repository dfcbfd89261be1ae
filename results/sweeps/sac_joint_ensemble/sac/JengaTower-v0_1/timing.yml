num_timesteps: 127525
steps_per_second: 54.3
wall_seconds_this_session: 2347.7
