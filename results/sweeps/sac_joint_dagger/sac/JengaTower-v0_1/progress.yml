num_timesteps: 146177
