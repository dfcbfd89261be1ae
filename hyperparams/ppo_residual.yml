# A residual on the frozen cartesian clone, trained by PPO for pace (fewer steps per block): 93.3% of whole towers
# across 3 seeds at 12% fewer steps than the expert (results/experiments/residual_cycles); seed 0's best_model.zip
# is models/ppo_residual_bc_sac_300k_online_JengaTower-v0.zip (run with --eval-freq 25000 --save-freq 25000).
# The clone acts; PPO adds up to the clone's own speed to its motion (never to its suction), starting at
# zero, and only while the cup is away from the tower (gate speed_away_from_tower): every placement and
# every departure from the tower is the clone's. Its critic is a state value: with gamma 1 and the sparse
# reward it learns the steps still to go. Failures cost 200 (fail_penalty), so none is quicker than a
# placement. Each training episode is one cycle of a whole build: any slot of a layer (start_partial_layer),
# the arm where the previous block's release left it (start_pose: released); from home, on whole layers only,
# it built 85% (results/sweeps/ppo_residual_away). Single-block episodes: on 3-block chains cut into per-block
# episodes (block_episodes: true) the pace was learned far more slowly. The periodic evaluation, and so
# best_model.zip, is 18 whole layers, one from each layer of the tower, from home.
JengaTower-v0:
  n_timesteps: 300000
  n_envs: 1
  env_kwargs: {action_mode: cartesian, blocks_per_episode: 1, start_layers: random, reward_type: sparse,
               start_partial_layer: true, start_pose: released}
  eval_episodes: 0
  chain_eval: {episodes: 18, env_kwargs: {blocks_per_episode: 3, start_partial_layer: false, start_pose: home}}
  residual: {base: models/bc_sac_JengaTower-v0.zip, scale: 1.0, gate: speed_away_from_tower, fail_penalty: 200,
             block_episodes: false, hold_steps: 20480, log_std: -1.0}
  policy: MultiInputPolicy
  n_steps: 2048
  batch_size: 256
  n_epochs: 10
  gamma: 1.0
  gae_lambda: 0.95
  clip_range: 0.1
  target_kl: 0.02
  learning_rate: 0.0003
  ent_coef: 0.0
  policy_kwargs: {net_arch: [256, 256], features_extractor_class: agents.features.JengaFeatures}
