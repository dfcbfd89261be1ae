algo: sac
env: JengaTower-v0
env_kwargs:
  action_mode: cartesian
  blocks_per_episode: 1
  start_layers: random
  reward_type: sparse
hyperparams:
  n_timesteps: 100000
  env_kwargs:
    action_mode: cartesian
    blocks_per_episode: 1
    start_layers: random
    reward_type: sparse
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
  replay_buffer_kwargs:
    n_sampled_goal: 4
    goal_selection_strategy: future
  policy_kwargs:
    net_arch:
    - 256
    - 256
    - 256
n_timesteps: 100000
n_envs: 1
seed: 0
demos: null
pretrain_epochs: 150
eval_episodes: 20
command: train.py --algo sac -conf hyperparams/sac_demos.yml --eval-freq 5000 --no-progress
