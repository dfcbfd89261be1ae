algo: sac
env: JengaTower-v0
env_kwargs:
  action_mode: joint
  blocks_per_episode: 1
  start_layers: random
  reward_type: sparse
hyperparams:
  n_timesteps: 0
  env_kwargs:
    action_mode: joint
    blocks_per_episode: 1
    start_layers: random
    reward_type: sparse
  expert:
    grasp: continuous
  policy: agents.ensemble.EnsembleSACPolicy
  demos: &id001
  - path: out/demos/dart_joint_continuous_chain6
    episodes: 240
    noise: 0.5
    suction_flip: 0.02
    seed: 100000
    env_kwargs:
      blocks_per_episode: 6
  - path: out/demos/dart_joint_continuous_top9
    episodes: 100
    noise: 0.5
    suction_flip: 0.02
    seed: 200000
    env_kwargs:
      blocks_per_episode: 9
      start_layers: 15
  pretrain_epochs: 30
  dagger:
    rounds: 2
    episodes: 10
    epochs: 10
    refit: continue
    learning_rate: 0.0001
    accept: better
    takeover_after: 150
  eval_episodes: 50
  chain_eval:
    episodes: 0
    tower_every: 1
    towers: 20
  buffer_size: 1000
  batch_size: 256
  policy_kwargs:
    ensemble_size: 3
    net_arch:
    - 256
    - 256
    - 256
    features_extractor_class: agents.features.JengaFeatures
n_timesteps: 0
n_envs: 1
seed: 1
demos: *id001
pretrain_epochs: 30
eval_episodes: 50
command: train.py --algo sac --env JengaTower-v0 --seed 1 -f logs/sweeps/sac_joint_continuous
  --run-id 2 --no-progress -conf hyperparams/sac_joint_continuous.yml --final-eval-episodes
  0
