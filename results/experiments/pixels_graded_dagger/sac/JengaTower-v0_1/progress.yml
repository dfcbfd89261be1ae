num_timesteps: 15697
