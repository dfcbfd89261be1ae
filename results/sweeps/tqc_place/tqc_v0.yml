# hyperparams/tqc.yml's ladder entry as these runs read it, on the ladder's first version (a collapse only
# ended the episode). hyperparams/tqc.yml now has it on the v1 ids, with HER copying the infos.
JengaPlace-v0:
  n_timesteps: 50000
  policy: MultiInputPolicy
  buffer_size: 300000
  batch_size: 256
  gamma: 0.95
  tau: 0.05
  learning_rate: 0.001
  learning_starts: 1000
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs: {n_sampled_goal: 4, goal_selection_strategy: future}
  policy_kwargs: {net_arch: [256, 256, 256], n_critics: 2}
