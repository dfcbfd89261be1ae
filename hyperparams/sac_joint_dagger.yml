# Joint action mode, behaviour cloning then DAgger: the actor of SAC cloned from the scripted expert's noisy
# (DART) 3-block episodes, as sac_joint.yml, then two DAgger rounds on the run's own policy
# (agents/dagger.py): each round the policy builds 10 whole towers (54 blocks from layer 0) while the expert
# labels every state it visits, those episodes join the pool, and the actor is cloned again on the pool for 40
# epochs (with 10, one seed rose from 0/20 to 5/20 builds and the other fell from 1/20 to 0/20:
# results/experiments/joint_dagger_epochs10). No RL steps: the online steps are the DAgger rounds' learner
# steps. The clone is evaluated at step 0 and the policy after each round, each time on 50 single blocks and
# 20 whole builds (chain_eval). python -m agents.sweep trains it over seeds. Its clone (sac_joint.yml's) built
# 0/20 and 1/20 whole towers on seeds 0 and 1 (2% and 73% of the blocks; seed 0's hovers over the first slot).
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
