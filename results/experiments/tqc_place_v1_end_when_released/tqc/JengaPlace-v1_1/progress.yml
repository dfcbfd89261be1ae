num_timesteps: 30000
