rounds:
- round: 0
  episodes: 10
  learner_steps: 108000
  learner_success: 0.0
  pool_transitions: 265845
  loss:
  - 0.02196
  - 0.01212
  num_timesteps: 108000
  wall_seconds: 404.1
- round: 1
  episodes: 10
  learner_steps: 65656
  learner_success: 0.3
  pool_transitions: 331501
  loss:
  - 0.02232
  - 0.01164
  num_timesteps: 173656
  wall_seconds: 253.9
