# A short SAC configuration for trying a sweep end to end in a few minutes (not a recipe for a
# good agent): 40 noisy expert episodes, a short clone, 2 000 anchored online steps.
#   python -m agents.sweep --algo sac --seeds 0 1 2 -conf hyperparams/sac_short.yml -f logs/sweep_short --ray-address local
JengaTower-v0:
  n_timesteps: 2000
  env_kwargs: {action_mode: cartesian, blocks_per_episode: 1, start_layers: random, reward_type: sparse}
  policy: MultiInputPolicy
  demos: {path: out/demos/dart_cartesian_short, episodes: 40, noise: 0.5, suction_flip: 0.02, seed: 100000}
  pretrain_epochs: 20
  eval_episodes: 10
  buffer_size: 50000
  batch_size: 128
  gamma: 0.95
  tau: 0.05
  learning_rate: 0.00003
  learning_starts: 0
  ent_coef: auto_0.01
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs: {n_sampled_goal: 4, goal_selection_strategy: future}
  policy_kwargs: {net_arch: [256, 256], features_extractor_class: agents.features.JengaFeatures}
  hold_actor_steps: 1000
  bc_steps: 1
