rounds:
- round: 0
  episodes: 100
  learner_steps: 15697
  learner_success: 0.96
  expert_steps: 697
  pool_transitions: 82409
  loss:
  - 0.04156
  - 0.03781
  num_timesteps: 15697
  wall_seconds: 734.7
- round: 1
  episodes: 100
  learner_steps: 15523
  learner_success: 0.99
  expert_steps: 523
  pool_transitions: 97932
  loss:
  - 0.04374
  - 0.03658
  num_timesteps: 31220
  wall_seconds: 782.1
- round: 2
  episodes: 100
  learner_steps: 14827
  learner_success: 1.0
  expert_steps: 341
  pool_transitions: 112759
  loss:
  - 0.0418
  - 0.03508
  num_timesteps: 46047
  wall_seconds: 1005.5
