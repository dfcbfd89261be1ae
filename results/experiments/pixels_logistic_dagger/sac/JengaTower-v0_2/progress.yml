num_timesteps: 15525
