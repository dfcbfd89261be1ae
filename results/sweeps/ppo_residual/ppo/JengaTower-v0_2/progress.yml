num_timesteps: 151552
