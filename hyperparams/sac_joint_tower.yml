# An experiment, not shipped: the recipe of sac.yml (long chains, two pooled DART datasets, clone
# only) in joint mode. 240 episodes of 6 blocks from random start layers (0-16; 11% of them place all
# six; 240 334 transitions) and 100 of 9 blocks from layer 15 (none places all nine; 141 330).
# Seeds 0 and 1 (results/sweeps/sac_joint_tower; seed 2 was stopped to free the machine): 200/200
# single blocks each, whole builds 0/10 and 0/10 (61% and 54% of the blocks), worse than the 3-block
# clone of sac_joint.yml (0/5, 4/5, 3/5).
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
