# PPO is on-policy: no HER; the dense reward gives it a gradient to follow.
JengaTower-v0:
  n_timesteps: 1000000
  n_envs: 2
  env_kwargs: {action_mode: cartesian, blocks_per_episode: 1, start_layers: random, reward_type: dense}
  policy: MultiInputPolicy
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: 0.0003
  ent_coef: 0.0
  policy_kwargs: {net_arch: [256, 256]}

# The task ladder's PPO baseline on the dense reward of JengaPlace: on-policy, cheap per step (no
# gradient step per env step), so its 30-minute budget is more steps than the off-policy runs': 180 000
# steps, at the 100 steps per second measured here with the periodic evaluation (two runs at once). On
# JengaPlaceDense-v0, where a collapse only ended the episode, the same entry learned to knock the tower
# over within 10 steps (results/sweeps/ppo_place_dense); v1 makes a failure cost every step left.
JengaPlaceDense-v1:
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
