num_timesteps: 24000
