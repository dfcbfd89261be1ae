rounds:
- round: 0
  episodes: 10
  learner_steps: 74082
  learner_success: 0.7
  expert_steps: 25011
  pool_transitions: 460926
  loss:
  - 0.02768
  - 0.01574
  num_timesteps: 74082
  wall_seconds: 446.6
- round: 1
  episodes: 10
  learner_steps: 62243
  learner_success: 1.0
  expert_steps: 719
  pool_transitions: 523169
  loss:
  - 0.02597
  - 0.01483
  num_timesteps: 136325
  wall_seconds: 448.5
