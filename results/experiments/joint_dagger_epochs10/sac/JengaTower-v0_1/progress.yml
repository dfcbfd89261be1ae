num_timesteps: 173656
