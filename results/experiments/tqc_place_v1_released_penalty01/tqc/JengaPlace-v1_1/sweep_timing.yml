wall_seconds: 1556.0
sessions:
- started: '2026-12-23T19:26:17+00:00'
  action: started
  wall_seconds: 1556.0
  returncode: 0
