num_timesteps: 46047
