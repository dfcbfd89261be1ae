# A policy from pixels: SAC's actor cloned from the scripted expert's noisy (DART) single-block
# demonstrations, seeing only what obs_mode "rgbd" gives it: the scene camera and the wrist camera
# (RGB and depth, 64 x 64 each) and the arm's proprioception (joint angles and speeds, the servo goal, the
# tool pose and the suction), no block, slot or tower field. SB3's CombinedExtractor gives each image its
# NatureCNN. The expert reads the state, so the demonstrations are recorded with obs_mode "state+rgbd"
# and cut to what the policy sees (agents.dataset.fit_observations). 64 px rather than 84: a batch of 256
# clones in 0.32 s against 0.95 s on one core here. No online steps; evaluated on 200 single blocks from
# random start layers (0-17).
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
    - {path: out/demos/dart_pixels_single, episodes: 200, noise: 0.5, suction_flip: 0.02, seed: 300000,
       env_kwargs: {obs_mode: state+rgbd}}
  pretrain_epochs: 30
  eval_episodes: 200
  buffer_size: 1000  # no RL steps: the replay buffer is never filled
  batch_size: 256
  policy_kwargs: {net_arch: [256, 256]}
