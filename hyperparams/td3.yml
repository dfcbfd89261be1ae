# TD3 + HER started from the scripted expert (rl-baselines3-zoo layout: one entry per env).
# 1. 300 noisy (DART) expert episodes of 3 blocks each (a whole layer, so the retreat from a
#    placed block and the neighbours of slots 1 and 2 are in the data) are recorded the first
#    time (out/demos/dart_cartesian_3blocks, about 10 minutes); they seed the replay buffer and
#    the actor is cloned on the expert's labels for 40 epochs, through the fixed feature map
#    agents.features.JengaFeatures.
# 2. Online TD3: the actor is held at the clone for hold_actor_steps while the critic learns,
#    then every gradient step is followed by bc_steps cloning steps (agents/finetune.py). Without
#    the hold and the anchor, 5 000 online steps took the clone from 100% to 0% success.
# 3. Every periodic evaluation (at 0, the clone, and each --eval-freq steps) also builds 10 whole towers,
#    so the curve shows whether the online phase unlearns what the clone chains.
JengaTower-v0:
  n_timesteps: 20000
  env_kwargs: {action_mode: cartesian, blocks_per_episode: 1, start_layers: random, reward_type: sparse}
  policy: MultiInputPolicy
  demos: {path: out/demos/dart_cartesian_3blocks, episodes: 300, noise: 0.5, suction_flip: 0.02, seed: 100000,
          env_kwargs: {blocks_per_episode: 3}}
  pretrain_epochs: 40
  buffer_size: 300000
  batch_size: 256
  gamma: 0.95
  tau: 0.05
  learning_rate: 0.00003
  learning_starts: 0
  noise_std: 0.05
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs: {n_sampled_goal: 4, goal_selection_strategy: future}
  policy_kwargs: {net_arch: [256, 256, 256], features_extractor_class: agents.features.JengaFeatures}
  hold_actor_steps: 5000
  bc_steps: 4
  chain_eval: {episodes: 0, tower_every: 1, towers: 10}
