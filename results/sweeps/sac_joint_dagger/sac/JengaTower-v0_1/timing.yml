num_timesteps: 146177
steps_per_second: 44.8
wall_seconds_this_session: 3261.7
