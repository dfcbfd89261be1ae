num_timesteps: 63957
