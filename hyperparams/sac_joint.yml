# Joint action mode (the shipped joint-mode SAC): the actor of SAC cloned from the scripted expert in
# joint mode, no online steps (n_timesteps 0; an earlier run of the online recipe, sac_online.yml,
# chose its step-0 clone as its best model). 300 noisy (DART) 3-block expert episodes (158 042
# transitions; noise 0.5, suction flips 0.02), recorded the first time into
# out/demos/dart_joint_3blocks, cloned for 40 epochs through agents.features.JengaFeatures.
# The one evaluation (step 0) is the run's result: 200 single blocks over all layers and 5 whole
# builds (chain_eval). Over seeds 0-2 (results/sweeps/sac_joint): 200/200 single blocks each, whole
# builds 0/5, 4/5, 3/5. Long chains (sac_joint_tower.yml) did worse for the whole tower.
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
