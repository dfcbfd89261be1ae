num_timesteps: 180224
