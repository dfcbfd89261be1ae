# Joint action mode, behaviour cloning then DAgger: the actor of SAC cloned from the scripted expert's noisy
# (DART) 3-block episodes, as sac_joint.yml, then three DAgger rounds on the run's own policy
# (agents/dagger.py): each round the policy builds 10 whole towers (54 blocks from layer 0) while the expert
# labels every state, the expert taking over whenever the policy has placed nothing for 150 steps; those
# episodes join the pool, and the actor is cloned afresh on the pool for 40 epochs. No RL steps: the online
# steps are the DAgger rounds' learner steps. The clone is evaluated at step 0 and the policy after each
# round, each time on 50 single blocks and 20 whole builds (chain_eval). Measured so far only with the
# expert that stalled at block 52 in joint mode (results/experiments/joint_dagger_fresh_takeover, stopped
# after one round: 0/20 -> 6/20 builds on seed 0, 1/20 -> 2/20 on seed 1); not yet with the fixed expert.
JengaTower-v0:
  n_timesteps: 0
  env_kwargs: {action_mode: joint, blocks_per_episode: 1, start_layers: random, reward_type: sparse}
  policy: MultiInputPolicy
  demos: {path: out/demos/dart_joint_3blocks, episodes: 300, noise: 0.5, suction_flip: 0.02, seed: 100000,
          env_kwargs: {blocks_per_episode: 3}}
  pretrain_epochs: 40
  dagger: {rounds: 3, episodes: 10, epochs: 40, refit: fresh, takeover_after: 150}
  eval_episodes: 50
  chain_eval: {episodes: 0, tower_every: 1, towers: 20}
  buffer_size: 1000  # no RL steps: the replay buffer is never filled
  batch_size: 256
  policy_kwargs: {net_arch: [256, 256, 256], features_extractor_class: agents.features.JengaFeatures}
