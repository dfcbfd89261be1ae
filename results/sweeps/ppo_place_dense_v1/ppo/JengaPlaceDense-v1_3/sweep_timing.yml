wall_seconds: 981.0
sessions:
- started: '2026-12-22T00:26:16+00:00'
  action: started
  wall_seconds: 981.0
  returncode: 0
