algo: sac
env: JengaTower-v0
env_kwargs:
  action_mode: cartesian
  blocks_per_episode: 1
  start_layers: random
  reward_type: sparse
  start_held: 1.0
  steps_per_block: 50
hyperparams:
  n_timesteps: 300000
  env_kwargs:
    action_mode: cartesian
    blocks_per_episode: 1
    start_layers: random
    reward_type: sparse
  policy: MultiInputPolicy
  buffer_size: 300000
  batch_size: 256
  gamma: 0.95
  tau: 0.05
  learning_rate: 0.001
  learning_starts: 2000
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs:
    n_sampled_goal: 4
    goal_selection_strategy: future
  policy_kwargs:
    net_arch:
    - 256
    - 256
    - 256
n_timesteps: 40000
n_envs: 1
seed: 0
demos: null
pretrain_epochs: 0
eval_episodes: 20
command: train.py --algo sac -n 40000 --env-kwargs start_held:1.0 steps_per_block:50
  --eval-freq 5000 --save-freq 5000 --final-eval-episodes 0 --no-progress
