rounds:
- round: 0
  episodes: 100
  learner_steps: 15525
  learner_success: 1.0
  expert_steps: 525
  pool_transitions: 82237
  loss:
  - 0.04082
  - 0.03691
  num_timesteps: 15525
  wall_seconds: 819.8
