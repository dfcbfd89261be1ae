# SAC + HER warm-started from scripted demonstrations (python -m agents.demos): the replay
# buffer starts with them and the actor is behaviour-cloned first; a small entropy
# coefficient keeps SAC from trading the cloned behaviour for entropy early on.
JengaTower-v0:
  n_timesteps: 100000
  env_kwargs: {action_mode: cartesian, blocks_per_episode: 1, start_layers: random, reward_type: sparse}
  policy: MultiInputPolicy
  demos: out/demos/scripted_cartesian
  pretrain_epochs: 150
  buffer_size: 300000
  batch_size: 256
  gamma: 0.95
  tau: 0.05
  learning_rate: 0.0003
  learning_starts: 0
  ent_coef: auto_0.01
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs: {n_sampled_goal: 4, goal_selection_strategy: future}
  policy_kwargs: {net_arch: [256, 256, 256]}
