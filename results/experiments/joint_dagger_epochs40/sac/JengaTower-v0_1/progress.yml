num_timesteps: 178334
