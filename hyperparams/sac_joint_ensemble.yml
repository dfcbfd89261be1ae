# Joint action mode, an ensemble clone then DAgger: the recipe of sac_joint_tower.yml (SAC's actor cloned
# from the scripted expert's noisy (DART) long chains: 240 episodes of 6 blocks, 100 of 9 from layer 15),
# with an actor of three heads that acts as their mean (agents.ensemble.EnsembleSACPolicy; each head is
# cloned on its own from its own initial weights, 30 epochs), then two DAgger rounds on the run's own
# policy (agents/dagger.py). Each round the ensemble builds 10 whole towers (54 blocks from layer 0) while
# the expert labels every state, the expert taking over whenever the policy has placed nothing for 150
# steps; those episodes join the pool, and every head goes on learning from its current weights on the
# pool for 10 epochs (refit: continue). No RL steps: the online steps are the DAgger rounds' learner
# steps. The clone is evaluated at step 0 and the policy after each round, each time on 50 single blocks
# and 20 whole builds (chain_eval).
JengaTower-v0:
  n_timesteps: 0
  env_kwargs: {action_mode: joint, blocks_per_episode: 1, start_layers: random, reward_type: sparse}
  policy: agents.ensemble.EnsembleSACPolicy
  demos:
    - {path: out/demos/dart_joint_chain6, episodes: 240, noise: 0.5, suction_flip: 0.02, seed: 100000,
       env_kwargs: {blocks_per_episode: 6}}
    - {path: out/demos/dart_joint_top9, episodes: 100, noise: 0.5, suction_flip: 0.02, seed: 200000,
       env_kwargs: {blocks_per_episode: 9, start_layers: 15}}
  pretrain_epochs: 30
  dagger: {rounds: 2, episodes: 10, epochs: 10, refit: continue, takeover_after: 150}
  eval_episodes: 50
  chain_eval: {episodes: 0, tower_every: 1, towers: 20}
  buffer_size: 1000  # no RL steps: the replay buffer is never filled
  batch_size: 256
  policy_kwargs: {ensemble_size: 3, net_arch: [256, 256, 256], features_extractor_class: agents.features.JengaFeatures}
