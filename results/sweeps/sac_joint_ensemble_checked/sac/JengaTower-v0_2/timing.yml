num_timesteps: 250903
steps_per_second: 93.8
wall_seconds_this_session: 2675.6
