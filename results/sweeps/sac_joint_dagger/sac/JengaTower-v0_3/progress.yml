num_timesteps: 140827
