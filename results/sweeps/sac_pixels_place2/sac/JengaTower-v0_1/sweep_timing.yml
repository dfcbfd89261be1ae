wall_seconds: 2873.0
sessions:
- started: '2026-12-23T21:13:16+00:00'
  action: started
  wall_seconds: 2873.0
  returncode: 0
