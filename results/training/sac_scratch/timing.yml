num_timesteps: 58234
steps_per_second: 19.8
wall_seconds_this_session: 2934.5
