num_timesteps: 50000
