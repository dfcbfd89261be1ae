rounds:
- round: 0
  episodes: 10
  learner_steps: 66585
  learner_success: 0.5
  expert_steps: 16971
  pool_transitions: 453429
  loss:
  - 0.02766
  - 0.01579
  num_timesteps: 66585
  wall_seconds: 470.1
- round: 1
  episodes: 10
  learner_steps: 60940
  learner_success: 1.0
  expert_steps: 317
  pool_transitions: 514369
  loss:
  - 0.02629
  - 0.01492
  num_timesteps: 127525
  wall_seconds: 588.0
