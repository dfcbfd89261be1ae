num_timesteps: 260145
