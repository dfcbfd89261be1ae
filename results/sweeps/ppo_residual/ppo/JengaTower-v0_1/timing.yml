num_timesteps: 151552
steps_per_second: 164.8
wall_seconds_this_session: 919.5
