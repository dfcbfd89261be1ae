algo: ppo
env: JengaPlaceDense-v1
env_kwargs: {}
hyperparams:
  n_timesteps: 180000
  n_envs: 2
  policy: MultiInputPolicy
  n_steps: 2048
  batch_size: 1024
  n_epochs: 5
  gamma: 0.9986095981503347
  gae_lambda: 0.9780422655346054
  learning_rate: 1.8713412964879427e-05
  ent_coef: 0.00030161098106203446
  clip_range: 0.2
  max_grad_norm: 0.33194266074180373
  policy_kwargs: dict(net_arch=dict(pi=[64], vf=[64]), activation_fn=nn.Tanh)
n_timesteps: 180000
n_envs: 2
seed: 1
demos: null
pretrain_epochs: 0
eval_episodes: 20
command: train.py --algo ppo --env JengaPlaceDense-v1 --seed 1 -f logs/sweeps/ppo_place_dense_v1_tuned
  --run-id 2 --no-progress -conf logs/tuned/ppo_tuned.yml --final-eval-episodes 0
  --eval-freq 18000 --eval-episodes 20
