# The whole tower, joint mode: the recipe of sac_tower.yml with action_mode joint. The actor of SAC
# cloned from long chains of the scripted expert in joint mode, no online steps (n_timesteps 0). Two
# DART datasets (noise 0.5, suction flips 0.02), recorded the first time and pooled: 240 episodes of
# 6 blocks from random start layers (0-16) and 100 of 9 blocks from layer 15 (the top three layers).
# The one evaluation (step 0) is the run's result: 200 single blocks over all layers and 10 whole
# builds (chain_eval); python -m agents.sweep trains it over seeds.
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
  chain_eval: {episodes: 0, tower_every: 1, towers: 10}
  buffer_size: 1000  # no online steps: the replay buffer is never filled
  batch_size: 256
  policy_kwargs: {net_arch: [256, 256, 256], features_extractor_class: agents.features.JengaFeatures}
