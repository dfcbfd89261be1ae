num_timesteps: 122121
