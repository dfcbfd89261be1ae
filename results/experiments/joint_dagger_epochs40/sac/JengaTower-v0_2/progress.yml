num_timesteps: 186304
