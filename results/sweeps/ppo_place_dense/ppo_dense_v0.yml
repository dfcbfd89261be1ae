# hyperparams/ppo.yml's ladder entry as these runs read it, for the first version of the Dense id (a collapse
# only ended the episode). The entry is the same on JengaPlaceDense-v1 in hyperparams/ppo.yml.
JengaPlaceDense-v0:
  n_timesteps: 180000
  n_envs: 2
  policy: MultiInputPolicy
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: 0.0003
  ent_coef: 0.0
  policy_kwargs: {net_arch: [256, 256]}
