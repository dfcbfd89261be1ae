num_timesteps: 301056
