rounds:
- round: 0
  episodes: 10
  learner_steps: 108000
  learner_success: 0.0
  pool_transitions: 265845
  loss:
  - 0.02196
  - 0.00762
  num_timesteps: 108000
  wall_seconds: 637.9
- round: 1
  episodes: 10
  learner_steps: 70334
  learner_success: 0.2
  pool_transitions: 336179
  loss:
  - 0.01878
  - 0.00628
  num_timesteps: 178334
  wall_seconds: 520.1
