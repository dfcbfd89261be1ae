wall_seconds: 1769.8
sessions:
- started: '2026-12-21T23:56:36+00:00'
  action: started
  wall_seconds: 1769.8
  returncode: 0
