num_timesteps: 40451
