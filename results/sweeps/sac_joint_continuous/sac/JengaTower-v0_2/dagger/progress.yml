rounds:
- round: 0
  episodes: 10
  learner_steps: 64741
  learner_success: 1.0
  expert_steps: 416
  pool_transitions: 457296
  loss:
  - 0.01443
  - 0.01224
  completed_alone: 0
  check_steps: 65048
  check_completed_alone: 0
  check_expert_steps: 337
  refit_kept: true
  num_timesteps: 129789
  wall_seconds: 823.9
- round: 1
  episodes: 10
  learner_steps: 65021
  learner_success: 1.0
  expert_steps: 306
  pool_transitions: 587365
  loss:
  - 0.01327
  - 0.01078
  completed_alone: 0
  check_steps: 65335
  check_completed_alone: 0
  check_expert_steps: 450
  refit_kept: false
  num_timesteps: 260145
  wall_seconds: 896.1
