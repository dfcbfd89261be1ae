num_timesteps: 281905
