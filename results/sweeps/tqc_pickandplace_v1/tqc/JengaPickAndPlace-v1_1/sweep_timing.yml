wall_seconds: 1524.0
sessions:
- started: '2026-12-23T15:10:06+00:00'
  action: started
  wall_seconds: 1524.0
  returncode: 0
