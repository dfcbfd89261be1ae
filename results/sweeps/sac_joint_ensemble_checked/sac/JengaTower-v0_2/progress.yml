num_timesteps: 250903
