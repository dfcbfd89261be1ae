# Joint action mode, the actor of SAC cloned from 300 noisy (DART) 3-block expert episodes (noise 0.5,
# suction flips 0.02), recorded the first time into out/demos/dart_joint_3blocks, 40 epochs through
# agents.features.JengaFeatures, no online steps. Shipped until 2026-12-18 (the joint model is now
# sac_joint_tower.yml's). Over seeds 0-2 (results/sweeps/sac_joint, data of the joint expert that stalled at
# block 52 and of an older physics): 200/200 single blocks each, whole builds 0/5, 4/5, 3/5; from a
# recording of 2026-12-18 with that expert, 0/20 and 1/20 (seeds 0, 1). Not yet re-measured with the
# expert that finishes the tower. sac_joint_dagger.yml starts from this clone.
JengaTower-v0:
  n_timesteps: 0
  env_kwargs: {action_mode: joint, blocks_per_episode: 1, start_layers: random, reward_type: sparse}
  policy: MultiInputPolicy
  demos: {path: out/demos/dart_joint_3blocks, episodes: 300, noise: 0.5, suction_flip: 0.02, seed: 100000,
          env_kwargs: {blocks_per_episode: 3}}
  pretrain_epochs: 40
  eval_episodes: 200
  chain_eval: {episodes: 0, tower_every: 1, towers: 5}
  buffer_size: 1000  # no online steps: the replay buffer is never filled
  batch_size: 256
  policy_kwargs: {net_arch: [256, 256, 256], features_extractor_class: agents.features.JengaFeatures}
