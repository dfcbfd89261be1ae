# A policy from pixels: SAC's actor cloned from the scripted expert's noisy (DART) single-block
# demonstrations, seeing only what obs_mode "rgbd" gives it: the scene camera and the wrist camera
# (RGB and depth, 64 x 64 each, 64 rather than 84 for the CPU), the arm's proprioception (joint angles and
# speeds, the servo goal, the tool pose and the suction) and the goal (the slot), no block or tower field.
# agents.pixels.PixelFeatures reads each camera's RGB-D as keypoints (a small CNN and a spatial softmax) and
# estimates the block's place with an auxiliary head, fitted (weight 10) to the state the demonstrations
# were recorded with. The expert reads the state, so they are recorded with obs_mode "state+rgbd" and cut
# to what the policy sees (agents.dataset.fit_observations). Its grasp heading is the continuous one, and it
# goes on down to the block within 8 deg of it (3 by default) and to the slot within 6 deg and 6 mm (2 deg,
# 4 mm): where the default expert's choice flips with a degree or two of heading (rise and turn, or go on
# down), a clone that sees the heading only that well averages the two and hovers, over the feeder block
# (results/experiments/pixels_pilot_default_expert) or 12 mm over the slot (results/sweeps/sac_pixels_place2).
# With descent: graded it lines up on the way down instead of going back up, and the cloning fits the suction
# command by cross-entropy (bc_suction_loss). Each of these experts places 60/60 noise-free.
# No online steps; evaluated on 200 single blocks from random start layers (0-17). Not solved yet: 0 of 200 on
# each of 2 seeds (results/sweeps/sac_pixels_logistic), the clone holding the block over its slot 2-11 mm off;
# the graded descent alone 0 and 0 (results/sweeps/sac_pixels_graded), and one DAgger round on those clones
# 0 and 26% (results/experiments/pixels_graded_dagger; docs/cameras.md).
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
    - {path: out/demos/dart_pixels_graded, episodes: 400, noise: 0.5, suction_flip: 0.02, seed: 300000,
       env_kwargs: {obs_mode: state+rgbd}}
  expert: {grasp: continuous, pick_yaw: 0.1396, place_yaw: 0.1047, place_xy: 0.006, descent: graded}  # rad, m: 8 deg, 6 deg, 6 mm
  pretrain_epochs: 16
  bc_suction_loss: logistic  # the release is a step or two of each episode: cross-entropy, not MSE on tanh
  eval_episodes: 200
  buffer_size: 1000  # no RL steps: the replay buffer is never filled
  batch_size: 256
  policy_kwargs: {net_arch: [256, 256], features_extractor_class: agents.pixels.PixelFeatures,
                  features_extractor_kwargs: {auxiliary_weight: 10}}
