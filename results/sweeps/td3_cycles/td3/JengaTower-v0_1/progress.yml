num_timesteps: 20000
