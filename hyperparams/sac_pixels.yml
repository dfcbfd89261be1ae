# A policy from pixels: SAC's actor cloned from the scripted expert's noisy (DART) single-block
# demonstrations, then taught by 4 DAgger rounds, seeing only what obs_mode "rgbd" gives it: the scene camera
# and the wrist camera (RGB and depth, 64 x 64 each, 64 rather than 84 for the CPU), the arm's proprioception
# (joint angles and speeds, the servo goal, the tool pose and the suction) and the goal (the slot), no block
# or tower field. agents.pixels.PixelFeatures reads each camera's RGB-D as keypoints (a small CNN and a
# spatial softmax) and estimates the block's place with an auxiliary head, fitted (weight 10) to the state
# the demonstrations were recorded with. The expert reads the state, so they are recorded with obs_mode
# "state+rgbd" and cut to what the policy sees (agents.dataset.fit_observations); it labels the DAgger
# rounds the same way. Its grasp heading is the continuous one, and it goes on down to the block within 8 deg
# of it (3 by default) and to the slot within 6 deg and 6 mm (2 deg, 4 mm), lining up on the way down
# (descent: graded): where the default expert's choice flips with a degree or two of heading (rise and turn,
# or go on down), a clone that sees the heading only that well averages the two and hovers
# (results/experiments/pixels_pilot_default_expert, results/sweeps/sac_pixels_place2). Each of these experts
# places 60/60 noise-free.
# A clone alone stalls over its slot (0 of 200 single blocks on each of 2 seeds, results/sweeps/
# sac_pixels_graded): the DAgger rounds put it where it goes wrong, with the expert taking over after 150
# steps without a placement. The cloning epochs (8) and the rounds' refits (2 epochs each) are what fits
# 60 minutes of training per seed on one core; run it with train.py --eval-freq 0, so that the rounds are
# not evaluated in between, the run once at its end, on 200 single blocks from random start layers (0-17).
# Three seeds (results/sweeps/sac_pixels_dagger, two at once): 82.5%, 90.5%, 87.5% of 200, in 43-45 min of
# training each; seed 0 is models/bc_dagger4_sac_pixels_JengaTower-v0.zip (docs/cameras.md).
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
  pretrain_epochs: 8
  dagger: {rounds: 4, episodes: 100, epochs: 2, refit: continue, learning_rate: 0.0003, takeover_after: 150,
           seed: 500000, env_kwargs: {blocks_per_episode: 1, start_layers: random, start_held: 0.0}}
  eval_episodes: 200
  buffer_size: 1000  # no RL steps: the replay buffer is never filled
  batch_size: 256
  policy_kwargs: {net_arch: [256, 256], features_extractor_class: agents.pixels.PixelFeatures,
                  features_extractor_kwargs: {auxiliary_weight: 10}}
