num_timesteps: 45000
