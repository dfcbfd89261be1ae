rounds:
- round: 0
  episodes: 10
  learner_steps: 59857
  learner_success: 1.0
  expert_steps: 159
  pool_transitions: 446701
  loss:
  - 0.02917
  - 0.01667
  num_timesteps: 59857
  wall_seconds: 488.5
- round: 1
  episodes: 10
  learner_steps: 63671
  learner_success: 1.0
  expert_steps: 1662
  pool_transitions: 510372
  loss:
  - 0.02806
  - 0.01562
  num_timesteps: 123528
  wall_seconds: 595.8
