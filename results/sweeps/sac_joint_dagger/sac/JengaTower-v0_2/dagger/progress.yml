rounds:
- round: 0
  episodes: 10
  learner_steps: 60287
  learner_success: 1.0
  expert_steps: 130
  pool_transitions: 447131
  loss:
  - 0.08873
  - 0.01372
  num_timesteps: 60287
  wall_seconds: 888.2
- round: 1
  episodes: 10
  learner_steps: 61834
  learner_success: 1.0
  expert_steps: 417
  pool_transitions: 508965
  loss:
  - 0.08575
  - 0.01378
  num_timesteps: 122121
  wall_seconds: 839.8
