num_timesteps: 136325
