num_timesteps: 139379
