# TD3 + HER started from the scripted expert (rl-baselines3-zoo layout: one entry per env).
# 1. The clone is sac.yml's: the same two DART datasets of long chains (240 episodes of 6 blocks, 100 of 9
#    blocks over the top three layers, from home on whole layers; recorded the first time, and shared with
#    sac.yml), which seed the replay buffer, and the actor cloned on the expert's labels for 40 epochs
#    through the fixed feature map agents.features.JengaFeatures.
# 2. Online TD3 on the cycles of a build: each single-block episode is any slot of a layer
#    (start_partial_layer), the arm at rest where the previous block's release left it (start_pose:
#    released), the states a whole build goes through. The actor is held at the clone for hold_actor_steps
#    while the critic learns; then every gradient step is followed by bc_steps cloning steps
#    (agents/finetune.py), and the actor moves on the critic every policy_delay-th of them. Without the hold
#    and the anchor, 5 000 online steps took the clone from 100% to 0% success; with TD3's policy_delay of 2
#    the actor lost the towers between 10 k and 20 k steps (results/experiments/td3_cycles_delay2); the
#    earlier recipe, a clone of 300 3-block episodes online from home, lost 3 of its 7
#    (results/training/td3_3blocks).
# 3. Every periodic evaluation (at 0, the clone, and each --eval-freq steps) also builds 10 whole towers,
#    so the curve shows whether the online phase unlearns what the clone chains (results/sweeps/td3_cycles).
JengaTower-v0:
  n_timesteps: 20000
  env_kwargs: {action_mode: cartesian, blocks_per_episode: 1, start_layers: random, reward_type: sparse,
               start_partial_layer: true, start_pose: released}
  policy: MultiInputPolicy
  demos:
    - {path: out/demos/dart_cartesian_chain6, episodes: 240, noise: 0.5, suction_flip: 0.02, seed: 100000,
       env_kwargs: {blocks_per_episode: 6, start_partial_layer: false, start_pose: home}}
    - {path: out/demos/dart_cartesian_top9, episodes: 100, noise: 0.5, suction_flip: 0.02, seed: 200000,
       env_kwargs: {blocks_per_episode: 9, start_layers: 15, start_partial_layer: false, start_pose: home}}
  pretrain_epochs: 40
  buffer_size: 450000  # the ~400 k demonstration transitions and every online one
  batch_size: 256
  gamma: 0.95
  tau: 0.05
  learning_rate: 0.00003
  learning_starts: 0
  noise_std: 0.05
  policy_delay: 8  # the actor moves every 8th gradient step (TD3's default 2), its anchor after every one
  replay_buffer_class: HerReplayBuffer
  replay_buffer_kwargs: {n_sampled_goal: 4, goal_selection_strategy: future}
  policy_kwargs: {net_arch: [256, 256, 256], features_extractor_class: agents.features.JengaFeatures}
  hold_actor_steps: 5000
  bc_steps: 4
  chain_eval: {episodes: 0, tower_every: 1, towers: 10}
