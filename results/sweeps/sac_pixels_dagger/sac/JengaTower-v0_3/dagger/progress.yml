rounds:
- round: 0
  episodes: 100
  learner_steps: 16139
  learner_success: 0.89
  expert_steps: 1139
  pool_transitions: 82851
  loss:
  - 0.05407
  - 0.05119
  num_timesteps: 16139
  wall_seconds: 400.8
- round: 1
  episodes: 100
  learner_steps: 15508
  learner_success: 1.0
  expert_steps: 508
  pool_transitions: 98359
  loss:
  - 0.05486
  - 0.05012
  num_timesteps: 31647
  wall_seconds: 461.6
- round: 2
  episodes: 100
  learner_steps: 13943
  learner_success: 1.0
  expert_steps: 271
  pool_transitions: 112302
  loss:
  - 0.04988
  - 0.04651
  num_timesteps: 45590
  wall_seconds: 455.2
- round: 3
  episodes: 100
  learner_steps: 14000
  learner_success: 0.99
  expert_steps: 289
  pool_transitions: 126302
  loss:
  - 0.05088
  - 0.04646
  num_timesteps: 59590
  wall_seconds: 536.5
