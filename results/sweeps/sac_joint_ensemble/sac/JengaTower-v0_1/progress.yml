num_timesteps: 127525
