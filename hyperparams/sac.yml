# The shipped SAC (rl-baselines3-zoo layout: one entry per env), built for the whole tower: the actor
# of SAC cloned from long chains of the scripted expert, no online steps (n_timesteps 0; the online
# recipe, sac_online.yml, chained worse: README "What mattered"). Two DART datasets (noise 0.5,
# suction flips 0.02), recorded the first time and pooled: 240 episodes of 6 blocks from random start layers (0-16) and 100 of 9 blocks from layer 15,
# the top three layers, where a clone of the first set alone stalled (block 52) or knocked the tower.
# The one evaluation (step 0) is the run's result: 200 single blocks over all layers and 20 whole
# builds (chain_eval); python -m agents.sweep trains it over seeds.
JengaTower-v0:
  n_timesteps: 0
  env_kwargs: {action_mode: cartesian, blocks_per_episode: 1, start_layers: random, reward_type: sparse}
  policy: MultiInputPolicy
  demos:
    - {path: out/demos/dart_cartesian_chain6, episodes: 240, noise: 0.5, suction_flip: 0.02, seed: 100000,
       env_kwargs: {blocks_per_episode: 6}}
    - {path: out/demos/dart_cartesian_top9, episodes: 100, noise: 0.5, suction_flip: 0.02, seed: 200000,
       env_kwargs: {blocks_per_episode: 9, start_layers: 15}}
  pretrain_epochs: 40
  eval_episodes: 200
  chain_eval: {episodes: 0, tower_every: 1, towers: 20}
  buffer_size: 1000  # no online steps: the replay buffer is never filled
  batch_size: 256
  policy_kwargs: {net_arch: [256, 256, 256], features_extractor_class: agents.features.JengaFeatures}

# The task ladder's from-scratch SAC + HER baseline on JengaPlace (the block starts in the cup above its
# slot), with tqc.yml's ladder settings. Its 30-minute budget: 45 000 steps, at the 25 steps per second
# measured here on v0 (two runs at once; on v1, beside a PPO run's three processes, 36-40 min:
# results/sweeps/sac_place_v1). On v1 a failure costs 1 per step left, which compute_reward reads from
# the infos: HER copies them. (The runs of results/sweeps/sac_place were on v0: sac_v0.yml there.)
JengaPlace-v1:
  n_timesteps: 45000
  policy: MultiInputPolicy
  buffer_size: 300000
  batch_size: 256
  gamma: 0.95
  tau: 0.05
  learning_rate: 0.001
  learning_starts: 1000
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs: {n_sampled_goal: 4, goal_selection_strategy: future, copy_info_dict: true}
  policy_kwargs: {net_arch: [256, 256, 256]}
