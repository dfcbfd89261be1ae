num_timesteps: 59590
