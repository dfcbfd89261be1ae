num_timesteps: 123528
