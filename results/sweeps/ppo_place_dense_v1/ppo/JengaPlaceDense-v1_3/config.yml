algo: ppo
env: JengaPlaceDense-v1
env_kwargs: {}
hyperparams:
  n_timesteps: 180000
  n_envs: 2
  policy: MultiInputPolicy
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: 0.0003
  ent_coef: 0.0
  policy_kwargs:
    net_arch:
    - 256
    - 256
n_timesteps: 180000
n_envs: 2
seed: 2
demos: null
pretrain_epochs: 0
eval_episodes: 20
command: train.py --algo ppo --env JengaPlaceDense-v1 --seed 2 -f logs/sweeps/ppo_place_dense_v1
  --run-id 3 --no-progress --final-eval-episodes 0 --eval-freq 18000
