# sac_joint_ensemble.yml with every DAgger refit checked before it is kept (accept: better): after its 10
# epochs on the pool, the refit ensemble builds 10 whole towers of its own (seeds of their own, labelled by
# the expert and pooled like the rest), and replaces the round's policy only if it completes at least as
# many with no step of the expert's as the round's policy completed of its 10 (the expert's takeover after
# 150 idle steps rescues a stall, so a rescued build does not count), and on a tie if the expert acted no
# more often in its builds; otherwise the round's policy stays.
# In sac_joint_ensemble.yml one continued refit took training seed 1 from 18/20 whole builds to 2/20, and
# seed 0's second from 20/20 to 0/20: at cloning's learning rate (1e-3) ten epochs redraw the actor, so the
# refit here starts at 1e-4 (then 1/3 and 1/10 of it, as cloning steps down) and moves it less.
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
  dagger: {rounds: 2, episodes: 10, epochs: 10, refit: continue, learning_rate: 0.0001, accept: better,
           takeover_after: 150}
  eval_episodes: 50
  chain_eval: {episodes: 0, tower_every: 1, towers: 20}
  buffer_size: 1000  # no RL steps: the replay buffer is never filled
  batch_size: 256
  policy_kwargs: {ensemble_size: 3, net_arch: [256, 256, 256], features_extractor_class: agents.features.JengaFeatures}
