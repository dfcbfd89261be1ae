num_timesteps: 0
