wall_seconds: 1476.1
sessions:
- started: '2026-12-15T09:34:02+00:00'
  action: started
  wall_seconds: 1476.1
  returncode: 0
