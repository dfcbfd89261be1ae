algo: sac
env: JengaTower-v0
env_kwargs:
  action_mode: cartesian
  blocks_per_episode: 1
  start_layers: random
  reward_type: sparse
  obs_mode: rgbd
  cameras: &id001
  - name: scene
    width: 64
    height: 64
  - name: wrist
    width: 64
    height: 64
hyperparams:
  n_timesteps: 0
  env_kwargs:
    action_mode: cartesian
    blocks_per_episode: 1
    start_layers: random
    reward_type: sparse
    obs_mode: rgbd
    cameras: *id001
  demos: &id002
  - path: out/demos/dart_pixels_graded
    episodes: 400
    noise: 0.5
    suction_flip: 0.02
    seed: 300000
    env_kwargs:
      obs_mode: state+rgbd
  expert:
    grasp: continuous
    pick_yaw: 0.1396
    place_yaw: 0.1047
    place_xy: 0.006
    descent: graded
  pretrain_epochs: 8
  dagger:
    rounds: 4
    episodes: 100
    epochs: 2
    refit: continue
    learning_rate: 0.0003
    takeover_after: 150
    seed: 500000
    env_kwargs:
      blocks_per_episode: 1
      start_layers: random
      start_held: 0.0
  eval_episodes: 200
  buffer_size: 1000
  batch_size: 256
  policy_kwargs:
    net_arch:
    - 256
    - 256
    features_extractor_class: agents.pixels.PixelFeatures
    features_extractor_kwargs:
      auxiliary_weight: 10
n_timesteps: 0
n_envs: 1
seed: 1
demos: *id002
pretrain_epochs: 8
eval_episodes: 200
command: train.py --algo sac --env JengaTower-v0 --seed 1 -f logs/sweeps/sac_pixels_dagger
  --run-id 2 --no-progress -conf hyperparams/sac_pixels.yml --eval-freq 0 --final-eval-episodes
  0
