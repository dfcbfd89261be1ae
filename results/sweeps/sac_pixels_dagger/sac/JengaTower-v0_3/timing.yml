num_timesteps: 59590
steps_per_second: 32.1
wall_seconds_this_session: 1854.3
