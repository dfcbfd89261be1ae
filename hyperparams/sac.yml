# SAC + HER, started from the scripted expert: 900 noisy (DART) expert episodes are recorded the
# first time (out/demos/dart_cartesian, ~8 min), seed the replay buffer and clone the actor for
# 40 epochs, through the fixed feature map agents.features.JengaFeatures; SAC then trains online.
# rl-baselines3-zoo layout: one entry per env.
JengaTower-v0:
  n_timesteps: 20000
  env_kwargs: {action_mode: cartesian, blocks_per_episode: 1, start_layers: random, reward_type: sparse}
  policy: MultiInputPolicy
  demos: {path: out/demos/dart_cartesian, episodes: 900, noise: 0.5, suction_flip: 0.02, seed: 100000}
  pretrain_epochs: 40
  buffer_size: 300000
  batch_size: 256
  gamma: 0.95
  tau: 0.05
  learning_rate: 0.0001
  learning_starts: 0
  ent_coef: auto_0.01
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs: {n_sampled_goal: 4, goal_selection_strategy: future}
  policy_kwargs: {net_arch: [256, 256, 256], features_extractor_class: agents.features.JengaFeatures}
  hold_actor_steps: 5000
  bc_steps: 1
