wall_seconds: 2150.9
sessions:
- started: '2026-12-23T17:33:17+00:00'
  action: started
  wall_seconds: 2150.9
  returncode: 0
