num_timesteps: 15472
