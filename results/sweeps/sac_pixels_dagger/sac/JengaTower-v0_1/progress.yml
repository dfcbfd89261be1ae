num_timesteps: 58951
