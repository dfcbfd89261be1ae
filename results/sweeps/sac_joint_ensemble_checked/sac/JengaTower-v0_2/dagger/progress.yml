rounds:
- round: 0
  episodes: 10
  learner_steps: 59857
  learner_success: 1.0
  expert_steps: 159
  pool_transitions: 446701
  loss:
  - 0.01913
  - 0.01664
  completed_alone: 2
  check_steps: 68484
  check_completed_alone: 0
  refit_kept: false
  num_timesteps: 128341
  wall_seconds: 617.9
- round: 1
  episodes: 10
  learner_steps: 60343
  learner_success: 1.0
  expert_steps: 165
  pool_transitions: 575528
  loss:
  - 0.02842
  - 0.01932
  completed_alone: 0
  check_steps: 62219
  check_completed_alone: 0
  refit_kept: true
  num_timesteps: 250903
  wall_seconds: 940.3
