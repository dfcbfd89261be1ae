# PPO on JengaPlaceDense-v1 with the best trial of rl-zoo's Optuna search (TPE sampler, median pruner,
# 10 trials of 40 000 steps, 4 evaluations of 10 episodes each; the objective, the zoo's, is the mean
# evaluation return): trial 1, one of the 4 random start-up trials, mean return -24.65. The sampled values
# turned into PPO's by rl_zoo3.hyperparams_opt.convert_onpolicy_params; n_envs and the policy are the
# default entry's (hyperparams/ppo.yml), as in the search. Its budget is that entry's: 180 000 steps.
JengaPlaceDense-v1:
  n_timesteps: 180000
  n_envs: 2
  policy: MultiInputPolicy
  n_steps: 2048
  batch_size: 1024
  n_epochs: 5
  gamma: 0.9986095981503347
  gae_lambda: 0.97804226553460543
  learning_rate: 1.8713412964879427e-05
  ent_coef: 0.00030161098106203446
  clip_range: 0.2
  max_grad_norm: 0.33194266074180373
  policy_kwargs: "dict(net_arch=dict(pi=[64], vf=[64]), activation_fn=nn.Tanh)"
