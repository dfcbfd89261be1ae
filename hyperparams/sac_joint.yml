# Joint action mode: SAC + HER from the scripted expert, the recipe of sac.yml with action_mode joint.
# 300 noisy (DART) 3-block expert episodes in joint mode (158 042 transitions), recorded the first time
# (out/demos/dart_joint_3blocks), seed the replay buffer and the actor is cloned for 40 epochs through
# agents.features.JengaFeatures; online SAC holds the actor for 5 000 steps, then anchors it.
# models/sac_joint_JengaTower-v0.zip is this run's step-0 best_model.zip (the clone; one training
# seed): 20/20 at steps 0 and 10 000 of the periodic evaluation; the run was stopped at 11 244 steps.
JengaTower-v0:
  n_timesteps: 20000
  env_kwargs: {action_mode: joint, blocks_per_episode: 1, start_layers: random, reward_type: sparse}
  policy: MultiInputPolicy
  demos: {path: out/demos/dart_joint_3blocks, episodes: 300, noise: 0.5, suction_flip: 0.02, seed: 100000,
          env_kwargs: {blocks_per_episode: 3}}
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
