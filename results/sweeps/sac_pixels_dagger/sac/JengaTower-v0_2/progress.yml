num_timesteps: 58673
