rounds:
- round: 0
  episodes: 10
  learner_steps: 62056
  learner_success: 0.9
  expert_steps: 430
  pool_transitions: 454611
  loss:
  - 0.01431
  - 0.01215
  completed_alone: 0
  check_steps: 65209
  check_completed_alone: 0
  check_expert_steps: 427
  refit_kept: true
  num_timesteps: 127265
  wall_seconds: 780.5
- round: 1
  episodes: 10
  learner_steps: 65115
  learner_success: 1.0
  expert_steps: 326
  pool_transitions: 584935
  loss:
  - 0.0132
  - 0.01081
  completed_alone: 0
  check_steps: 64901
  check_completed_alone: 0
  check_expert_steps: 365
  refit_kept: false
  num_timesteps: 257281
  wall_seconds: 903.3
