rounds:
- round: 0
  episodes: 10
  learner_steps: 78013
  learner_success: 0.0
  expert_steps: 36156
  pool_transitions: 235858
  loss:
  - 0.09669
  - 0.01493
  num_timesteps: 78013
  wall_seconds: 735.8
- round: 1
  episodes: 10
  learner_steps: 91513
  learner_success: 0.4
  expert_steps: 28383
  pool_transitions: 327371
  loss:
  - 0.08454
  - 0.01298
  num_timesteps: 169526
  wall_seconds: 1125.4
