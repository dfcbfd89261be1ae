rounds:
- round: 0
  episodes: 10
  learner_steps: 78304
  learner_success: 0.2
  pool_transitions: 236149
  loss:
  - 0.03226
  - 0.01072
  num_timesteps: 78304
  wall_seconds: 582.5
- round: 1
  episodes: 10
  learner_steps: 108000
  learner_success: 0.0
  pool_transitions: 344149
  loss:
  - 0.01785
  - 0.00632
  num_timesteps: 186304
  wall_seconds: 590.6
