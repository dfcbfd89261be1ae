num_timesteps: 186304
steps_per_second: 71.6
wall_seconds_this_session: 2601.4
