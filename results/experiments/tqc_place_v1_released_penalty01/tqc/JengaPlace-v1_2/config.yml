algo: tqc
env: JengaPlace-v1
env_kwargs:
  end_when_released: true
  failure_penalty: 0.1
hyperparams:
  n_timesteps: 30000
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
    n_critics: 2
n_timesteps: 24000
n_envs: 1
seed: 1
demos: null
pretrain_epochs: 0
eval_episodes: 20
command: train.py --algo tqc --env JengaPlace-v1 --seed 1 -f logs/sweeps/tqc_place_v1_released_penalty01
  --run-id 2 --no-progress --env-kwargs end_when_released:True failure_penalty:0.1
  -n 24000 --final-eval-episodes 0 --eval-freq 6000 --eval-episodes 20
