num_timesteps: 63957
steps_per_second: 17.2
wall_seconds_this_session: 3714.8
