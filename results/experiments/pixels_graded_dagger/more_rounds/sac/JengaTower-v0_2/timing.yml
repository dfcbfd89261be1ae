num_timesteps: 40451
steps_per_second: 11.2
wall_seconds_this_session: 2240.0
