rounds:
- round: 0
  episodes: 10
  learner_steps: 80551
  learner_success: 0.0
  expert_steps: 58753
  pool_transitions: 467395
  loss:
  - 0.08013
  - 0.01183
  num_timesteps: 80551
  wall_seconds: 803.3
- round: 1
  episodes: 10
  learner_steps: 65626
  learner_success: 0.9
  expert_steps: 10602
  pool_transitions: 533021
  loss:
  - 0.07473
  - 0.01159
  num_timesteps: 146177
  wall_seconds: 861.1
