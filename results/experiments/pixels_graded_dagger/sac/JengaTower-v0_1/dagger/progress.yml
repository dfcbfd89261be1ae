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
