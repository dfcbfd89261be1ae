num_timesteps: 28199
steps_per_second: 18.9
wall_seconds_this_session: 1492.5
