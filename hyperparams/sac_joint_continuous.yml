# sac_joint_ensemble_checked.yml with demonstrations and labels from the expert whose grasp heading is
# continuous (expert: {grasp: continuous}; agents.scripted.ExpertSettings). On every other layer the
# default expert's choice of grasp heading ties between two headings, and the feeder's yaw jitter flips
# it: q5 at the pick is near +45 deg or near -45 deg for blocks a few degrees apart. A clone cannot copy
# that jump. In sac_joint_ensemble.yml every one of 83 failed whole builds stopped on an even layer,
# mostly hovering over the feeder block with q5 between the two. The continuous expert splits the same
# turn evenly between pick and slot, on the side the feeder's nominal pose gives, so q5 follows the
# block's jitter smoothly. The datasets have paths of their own: they differ from the default expert's.
# One DAgger round: with two (results/sweeps/sac_joint_continuous), the second round's refit was refused
# by its check on every seed, so the final weights were round 0's on all three, and the second round cost
# 20 minutes a run (70 min against the 60 the compute budget gives a seed).
JengaTower-v0:
  n_timesteps: 0
  env_kwargs: {action_mode: joint, blocks_per_episode: 1, start_layers: random, reward_type: sparse}
  expert: {grasp: continuous}
  policy: agents.ensemble.EnsembleSACPolicy
  demos:
    - {path: out/demos/dart_joint_continuous_chain6, episodes: 240, noise: 0.5, suction_flip: 0.02,
       seed: 100000, env_kwargs: {blocks_per_episode: 6}}
    - {path: out/demos/dart_joint_continuous_top9, episodes: 100, noise: 0.5, suction_flip: 0.02,
       seed: 200000, env_kwargs: {blocks_per_episode: 9, start_layers: 15}}
  pretrain_epochs: 30
  dagger: {rounds: 1, episodes: 10, epochs: 10, refit: continue, learning_rate: 0.0001, accept: better,
           takeover_after: 150}
  eval_episodes: 50
  chain_eval: {episodes: 0, tower_every: 1, towers: 20}
  buffer_size: 1000  # no RL steps: the replay buffer is never filled
  batch_size: 256
  policy_kwargs: {ensemble_size: 3, net_arch: [256, 256, 256], features_extractor_class: agents.features.JengaFeatures}
