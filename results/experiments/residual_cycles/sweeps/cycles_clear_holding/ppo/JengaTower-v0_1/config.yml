algo: ppo
env: JengaTower-v0
env_kwargs:
  action_mode: cartesian
  blocks_per_episode: 1
  start_layers: random
  reward_type: sparse
  start_partial_layer: true
  start_pose: released
hyperparams:
  n_timesteps: 300000
  n_envs: 1
  env_kwargs:
    action_mode: cartesian
    blocks_per_episode: 1
    start_layers: random
    reward_type: sparse
    start_partial_layer: true
    start_pose: released
  eval_episodes: 0
  chain_eval:
    episodes: 18
    env_kwargs:
      blocks_per_episode: 3
      start_partial_layer: false
      start_pose: home
  residual:
    base: models/bc_sac_JengaTower-v0.zip
    scale: 1.0
    gate: speed_clear_of_tower
    turn: holding
    fail_penalty: 200
    block_episodes: false
    hold_steps: 20480
    log_std: -1.0
  policy: MultiInputPolicy
  n_steps: 2048
  batch_size: 256
  n_epochs: 10
  gamma: 1.0
  gae_lambda: 0.95
  clip_range: 0.1
  target_kl: 0.02
  learning_rate: 0.0003
  ent_coef: 0.0
  policy_kwargs:
    net_arch:
    - 256
    - 256
    features_extractor_class: agents.features.JengaFeatures
n_timesteps: 300000
n_envs: 1
seed: 0
demos: null
pretrain_epochs: 0
eval_episodes: 0
command: train.py --algo ppo --env JengaTower-v0 --seed 0 -f logs/sweeps/ppo_residual_cycles_clear_holding
  --run-id 1 --no-progress -conf results/experiments/residual_cycles/ppo_residual_cycles_clear_holding.yml
  --eval-freq 25000 --save-freq 25000 --final-eval-episodes 0
