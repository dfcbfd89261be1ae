rounds:
- round: 0
  episodes: 10
  learner_steps: 63957
  learner_success: 0.2
  expert_steps: 18553
  pool_transitions: 221802
  loss:
  - 0.10686
  - 0.01619
  num_timesteps: 63957
  wall_seconds: 709.7
