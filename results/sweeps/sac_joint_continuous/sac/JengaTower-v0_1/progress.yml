num_timesteps: 257281
