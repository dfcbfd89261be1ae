rounds:
- round: 0
  episodes: 100
  learner_steps: 15472
  learner_success: 1.0
  expert_steps: 472
  pool_transitions: 82184
  loss:
  - 0.04184
  - 0.03673
  num_timesteps: 15472
  wall_seconds: 765.0
