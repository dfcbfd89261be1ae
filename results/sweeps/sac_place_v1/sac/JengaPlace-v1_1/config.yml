algo: sac
env: JengaPlace-v1
env_kwargs: {}
hyperparams:
  n_timesteps: 45000
  policy: MultiInputPolicy
  buffer_size: 300000
  batch_size: 256
  gamma: 0.95
  tau: 0.05
  learning_rate: 0.001
  learning_starts: 1000
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs:
    n_sampled_goal: 4
    goal_selection_strategy: future
    copy_info_dict: true
  policy_kwargs:
    net_arch:
    - 256
    - 256
    - 256
n_timesteps: 45000
n_envs: 1
seed: 0
demos: null
pretrain_epochs: 0
eval_episodes: 20
command: train.py --algo sac --env JengaPlace-v1 --seed 0 -f logs/sweeps/sac_place_v1
  --run-id 1 --no-progress --final-eval-episodes 0 --eval-freq 9000 --eval-episodes
  20
