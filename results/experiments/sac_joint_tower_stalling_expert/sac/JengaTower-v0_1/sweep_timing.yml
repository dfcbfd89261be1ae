wall_seconds: 1553.6
sessions:
- started: '2026-12-15T09:34:02+00:00'
  action: started
  wall_seconds: 1553.6
  returncode: 0
