algo: sac
env: JengaTower-v0
env_kwargs:
  action_mode: joint
  blocks_per_episode: 1
  reward_type: sparse
  start_layers: random
hyperparams:
  batch_size: 256
  buffer_size: 1000
  chain_eval:
    episodes: 0
    tower_every: 1
    towers: 20
  demos: &id001
    env_kwargs:
      blocks_per_episode: 3
    episodes: 300
    noise: 0.5
    path: out/demos/dart_joint_3blocks
    seed: 100000
    suction_flip: 0.02
  env_kwargs:
    action_mode: joint
    blocks_per_episode: 1
    reward_type: sparse
    start_layers: random
  eval_episodes: 200
  n_timesteps: 0
  policy: MultiInputPolicy
  policy_kwargs:
    features_extractor_class: agents.features.JengaFeatures
    net_arch:
    - 256
    - 256
    - 256
  pretrain_epochs: 40
n_timesteps: 0
n_envs: 1
seed: 0
demos: *id001
pretrain_epochs: 40
eval_episodes: 200
command: train.py --algo sac -conf sac_joint20.yml -f logs --seed
  0 --no-progress --final-eval-episodes 0
