# TQC + HER (sb3-contrib), the rl-zoo choice for panda-gym's manipulation tasks.
JengaTower-v0:
  n_timesteps: 300000
  env_kwargs: {action_mode: cartesian, blocks_per_episode: 1, start_layers: random, reward_type: sparse}
  policy: MultiInputPolicy
  buffer_size: 300000
  batch_size: 256
  gamma: 0.95
  tau: 0.05
  learning_rate: 0.001
  learning_starts: 2000
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs: {n_sampled_goal: 4, goal_selection_strategy: future}
  policy_kwargs: {net_arch: [256, 256, 256], n_critics: 2}

# The task ladder's from-scratch baselines (jenga_gym/registration.py): TQC + HER on the sparse reward, as
# rl-zoo runs panda-gym, at a size this 2-core CPU can train: 3 x 256 units and batches of 256 (rl-zoo's
# panda entries: 3 x 512, batch 2048). The budget, 30 minutes with two runs at once: 30 000 steps, at the
# 21 steps per second measured here on JengaPlace-v1. On v1 a failure costs 1 per step left, which
# compute_reward reads from the infos: HER copies them. (results/sweeps/tqc_place ran 50 000 steps on v0 in
# 54 minutes: tqc_v0.yml there.) The ids carry their own environment arguments, so the entries have none
# (python -m rl_zoo3.train --algo tqc --env JengaPlace-v1 --gym-packages jenga_gym -conf hyperparams/tqc.yml).
JengaPlace-v1: &ladder_tqc
  n_timesteps: 30000
  policy: MultiInputPolicy
  buffer_size: 300000
  batch_size: 256
  gamma: 0.95
  tau: 0.05
  learning_rate: 0.001
  learning_starts: 1000
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs: {n_sampled_goal: 4, goal_selection_strategy: future, copy_info_dict: true}
  policy_kwargs: {net_arch: [256, 256, 256], n_critics: 2}
JengaPickAndPlace-v1: *ladder_tqc
JengaLayer-v1: *ladder_tqc
