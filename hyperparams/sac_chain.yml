# Experiment (issue "learned agents that build the whole tower"), one training seed: demonstrations
# of 6-block chains from random start layers instead of single layers, and 3-block training episodes.
# 240 noisy (DART) expert episodes of 6 blocks each (237 944 transitions, 8.4 min) seed the replay
# buffer and the actor is cloned for 40 epochs through agents.features.JengaFeatures; online SAC
# holds the actor, then anchors it (agents/finetune.py) as in sac.yml. Its clone (the step-0
# best_model.zip) placed 1010/1080 blocks in 20 whole builds but completed 3 (results/experiments/
# sac_chain6_clone): 10 builds stalled at block 52, the top layer, 7 collapsed after 46-52 blocks.
JengaTower-v0:
  n_timesteps: 20000
  env_kwargs: {action_mode: cartesian, blocks_per_episode: 3, start_layers: random, reward_type: sparse}
  policy: MultiInputPolicy
  demos: {path: out/demos/dart_cartesian_chain6, episodes: 240, noise: 0.5, suction_flip: 0.02, seed: 100000,
          env_kwargs: {blocks_per_episode: 6}}
  pretrain_epochs: 40
  buffer_size: 300000
  batch_size: 256
  gamma: 0.95
  tau: 0.05
  learning_rate: 0.00003
  learning_starts: 0
  ent_coef: auto_0.01
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs: {n_sampled_goal: 4, goal_selection_strategy: future}
  policy_kwargs: {net_arch: [256, 256, 256], features_extractor_class: agents.features.JengaFeatures}
  hold_actor_steps: 5000
  bc_steps: 4
