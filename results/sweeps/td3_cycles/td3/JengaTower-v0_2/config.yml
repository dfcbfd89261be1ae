algo: td3
env: JengaTower-v0
env_kwargs:
  action_mode: cartesian
  blocks_per_episode: 1
  start_layers: random
  reward_type: sparse
  start_partial_layer: true
  start_pose: released
hyperparams:
  n_timesteps: 20000
  env_kwargs:
    action_mode: cartesian
    blocks_per_episode: 1
    start_layers: random
    reward_type: sparse
    start_partial_layer: true
    start_pose: released
  policy: MultiInputPolicy
  demos: &id001
  - path: out/demos/dart_cartesian_chain6
    episodes: 240
    noise: 0.5
    suction_flip: 0.02
    seed: 100000
    env_kwargs:
      blocks_per_episode: 6
      start_partial_layer: false
      start_pose: home
  - path: out/demos/dart_cartesian_top9
    episodes: 100
    noise: 0.5
    suction_flip: 0.02
    seed: 200000
    env_kwargs:
      blocks_per_episode: 9
      start_layers: 15
      start_partial_layer: false
      start_pose: home
  pretrain_epochs: 40
  buffer_size: 450000
  batch_size: 256
  gamma: 0.95
  tau: 0.05
  learning_rate: 3.0e-05
  learning_starts: 0
  noise_std: 0.05
  policy_delay: 8
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs:
    n_sampled_goal: 4
    goal_selection_strategy: future
  policy_kwargs:
    net_arch:
    - 256
    - 256
    - 256
    features_extractor_class: agents.features.JengaFeatures
  hold_actor_steps: 5000
  bc_steps: 4
  chain_eval:
    episodes: 0
    tower_every: 1
    towers: 10
n_timesteps: 20000
n_envs: 1
seed: 1
demos: *id001
pretrain_epochs: 40
eval_episodes: 20
command: train.py --algo td3 --env JengaTower-v0 --seed 1 -f logs/sweeps/td3_cycles_delay8
  --run-id 2 --no-progress -conf hyperparams/td3.yml
