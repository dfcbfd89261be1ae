rounds:
- round: 0
  episodes: 100
  learner_steps: 16188
  learner_success: 0.88
  expert_steps: 1188
  pool_transitions: 82900
  loss:
  - 0.05338
  - 0.05065
  num_timesteps: 16188
  wall_seconds: 366.4
- round: 1
  episodes: 100
  learner_steps: 15488
  learner_success: 1.0
  expert_steps: 488
  pool_transitions: 98388
  loss:
  - 0.05724
  - 0.05445
  num_timesteps: 31676
  wall_seconds: 424.8
- round: 2
  episodes: 100
  learner_steps: 15357
  learner_success: 1.0
  expert_steps: 357
  pool_transitions: 113745
  loss:
  - 0.06121
  - 0.05397
  num_timesteps: 47033
  wall_seconds: 451.1
- round: 3
  episodes: 100
  learner_steps: 11918
  learner_success: 1.0
  expert_steps: 140
  pool_transitions: 125663
  loss:
  - 0.05492
  - 0.05051
  num_timesteps: 58951
  wall_seconds: 446.6
