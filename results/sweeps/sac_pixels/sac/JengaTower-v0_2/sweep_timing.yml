wall_seconds: 2700.5
sessions:
- started: '2026-12-23T22:04:07+00:00'
  action: started
  wall_seconds: 2700.5
  returncode: 0
