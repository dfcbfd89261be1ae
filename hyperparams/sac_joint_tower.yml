# The shipped joint-mode SAC (models/bc_sac_joint_JengaTower-v0.zip is training seed 0): the recipe of
# sac.yml in joint mode, the actor of SAC cloned from long chains, no online steps. Two DART datasets (noise
# 0.5, suction flips 0.02), recorded the first time and pooled: 240 episodes of 6 blocks from random start
# layers (242 636 transitions; 25 place all six) and 100 of 9 blocks from layer 15 (144 208; 2 place all
# nine). The one evaluation (step 0) is the run's result: 200 single blocks over all layers and 20 whole
# builds. Seeds 0-2 from a fresh clone (results/sweeps/sac_joint_tower): single blocks 200, 200, 198 of
# 200; whole builds 3/20, 14/20, 0/20. With the data of the joint expert that stalled at block 52
# (before 2026-12-18) the same recipe built 0/10 and 0/10.
JengaTower-v0:
  n_timesteps: 0
  env_kwargs: {action_mode: joint, blocks_per_episode: 1, start_layers: random, reward_type: sparse}
  policy: MultiInputPolicy
  demos:
    - {path: out/demos/dart_joint_chain6, episodes: 240, noise: 0.5, suction_flip: 0.02, seed: 100000,
       env_kwargs: {blocks_per_episode: 6}}
    - {path: out/demos/dart_joint_top9, episodes: 100, noise: 0.5, suction_flip: 0.02, seed: 200000,
       env_kwargs: {blocks_per_episode: 9, start_layers: 15}}
  pretrain_epochs: 40
  eval_episodes: 200
  chain_eval: {episodes: 0, tower_every: 1, towers: 20}
  buffer_size: 1000  # no online steps: the replay buffer is never filled
  batch_size: 256
  policy_kwargs: {net_arch: [256, 256, 256], features_extractor_class: agents.features.JengaFeatures}
