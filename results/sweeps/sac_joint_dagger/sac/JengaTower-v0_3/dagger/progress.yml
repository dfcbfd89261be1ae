rounds:
- round: 0
  episodes: 10
  learner_steps: 75499
  learner_success: 0.4
  expert_steps: 37344
  pool_transitions: 462343
  loss:
  - 0.08381
  - 0.01233
  num_timesteps: 75499
  wall_seconds: 662.7
- round: 1
  episodes: 10
  learner_steps: 65328
  learner_success: 0.6
  expert_steps: 4933
  pool_transitions: 527671
  loss:
  - 0.07984
  - 0.01272
  num_timesteps: 140827
  wall_seconds: 815.2
