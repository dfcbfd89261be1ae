algo: sac
env: JengaTower-v0
env_kwargs:
  action_mode: cartesian
  blocks_per_episode: 1
  start_layers: random
  reward_type: sparse
hyperparams:
  n_timesteps: 0
  env_kwargs:
    action_mode: cartesian
    blocks_per_episode: 1
    start_layers: random
    reward_type: sparse
  policy: MultiInputPolicy
  demos: &id001
  - path: out/demos/dart_cartesian_chain6
    episodes: 240
    noise: 0.5
    suction_flip: 0.02
    seed: 100000
    env_kwargs:
      blocks_per_episode: 6
  - path: out/demos/dart_cartesian_top9
    episodes: 100
    noise: 0.5
    suction_flip: 0.02
    seed: 200000
    env_kwargs:
      blocks_per_episode: 9
      start_layers: 15
  pretrain_epochs: 40
  eval_episodes: 200
  chain_eval:
    episodes: 0
    tower_every: 1
    towers: 20
  buffer_size: 1000
  batch_size: 256
  policy_kwargs:
    net_arch:
    - 256
    - 256
    - 256
    features_extractor_class: agents.features.JengaFeatures
n_timesteps: 0
n_envs: 1
seed: 0
demos: *id001
pretrain_epochs: 40
eval_episodes: 200
command: train.py --algo sac --no-progress
