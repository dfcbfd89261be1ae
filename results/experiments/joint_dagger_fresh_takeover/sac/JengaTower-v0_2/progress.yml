num_timesteps: 169526
