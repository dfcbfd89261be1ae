wall_seconds: 1593.0
sessions:
- started: '2026-12-23T14:43:27+00:00'
  action: started
  wall_seconds: 1593.0
  returncode: 0
