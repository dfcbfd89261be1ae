# The pilot of agents.pixels.PixelFeatures on demonstrations of the default expert (balanced grasp, pick_yaw
# 3 deg): 8 epochs, auxiliary weight 10, 40 evaluation episodes.
JengaTower-v0:
  n_timesteps: 0
  env_kwargs:
    action_mode: cartesian
    blocks_per_episode: 1
    start_layers: random
    reward_type: sparse
    obs_mode: rgbd
    cameras:
      - {name: scene, width: 64, height: 64}
      - {name: wrist, width: 64, height: 64}
  demos:
    - {path: out/demos/dart_pixels_single400, episodes: 400, noise: 0.5, suction_flip: 0.02, seed: 300000,
       env_kwargs: {obs_mode: state+rgbd}}
  pretrain_epochs: 8
  eval_episodes: 40
  buffer_size: 1000  # no RL steps: the replay buffer is never filled
  batch_size: 256
  policy_kwargs: {net_arch: [256, 256], features_extractor_class: agents.pixels.PixelFeatures, features_extractor_kwargs: {auxiliary_weight: 10}}
