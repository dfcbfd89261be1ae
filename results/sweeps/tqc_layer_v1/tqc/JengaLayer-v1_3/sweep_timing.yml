wall_seconds: 1667.0
sessions:
- started: '2026-12-23T16:29:54+00:00'
  action: started
  wall_seconds: 1667.0
  returncode: 0
