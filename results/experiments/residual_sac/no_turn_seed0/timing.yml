num_timesteps: 139379
steps_per_second: 111.0
wall_seconds_this_session: 1255.6
