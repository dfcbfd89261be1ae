rounds:
- round: 0
  episodes: 10
  learner_steps: 86660
  learner_success: 0.4
  expert_steps: 21810
  pool_transitions: 479215
  loss:
  - 0.0136
  - 0.01145
  completed_alone: 0
  check_steps: 65156
  check_completed_alone: 0
  check_expert_steps: 385
  refit_kept: true
  num_timesteps: 151816
  wall_seconds: 909.6
- round: 1
  episodes: 10
  learner_steps: 64940
  learner_success: 1.0
  expert_steps: 321
  pool_transitions: 609311
  loss:
  - 0.0123
  - 0.01008
  completed_alone: 0
  check_steps: 65149
  check_completed_alone: 0
  check_expert_steps: 420
  refit_kept: false
  num_timesteps: 281905
  wall_seconds: 938.7
