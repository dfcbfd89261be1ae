rounds:
- round: 0
  episodes: 100
  learner_steps: 15472
  learner_success: 1.0
  expert_steps: 472
  pool_transitions: 82184
  loss:
  - 0.04184
  - 0.03673
  num_timesteps: 15472
  wall_seconds: 765.0
- round: 1
  episodes: 100
  learner_steps: 13832
  learner_success: 1.0
  expert_steps: 282
  pool_transitions: 96016
  loss:
  - 0.04035
  - 0.03495
  num_timesteps: 29304
  wall_seconds: 850.0
- round: 2
  episodes: 100
  learner_steps: 11147
  learner_success: 1.0
  expert_steps: 69
  pool_transitions: 107163
  loss:
  - 0.03687
  - 0.03228
  num_timesteps: 40451
  wall_seconds: 878.8
