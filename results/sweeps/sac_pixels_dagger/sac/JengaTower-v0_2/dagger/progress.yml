rounds:
- round: 0
  episodes: 100
  learner_steps: 15771
  learner_success: 0.98
  expert_steps: 771
  pool_transitions: 82483
  loss:
  - 0.05455
  - 0.05186
  num_timesteps: 15771
  wall_seconds: 379.9
- round: 1
  episodes: 100
  learner_steps: 15859
  learner_success: 0.92
  expert_steps: 859
  pool_transitions: 98342
  loss:
  - 0.05189
  - 0.04918
  num_timesteps: 31630
  wall_seconds: 428.3
- round: 2
  episodes: 100
  learner_steps: 15334
  learner_success: 1.0
  expert_steps: 383
  pool_transitions: 113676
  loss:
  - 0.05735
  - 0.05187
  num_timesteps: 46964
  wall_seconds: 463.2
- round: 3
  episodes: 100
  learner_steps: 11709
  learner_success: 1.0
  expert_steps: 111
  pool_transitions: 125385
  loss:
  - 0.0511
  - 0.04695
  num_timesteps: 58673
  wall_seconds: 452.0
