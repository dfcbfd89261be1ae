wall_seconds: 1804.0
sessions:
- started: '2026-12-21T23:47:31+00:00'
  action: started
  wall_seconds: 1804.0
  returncode: 0
