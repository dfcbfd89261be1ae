wall_seconds: 1765.2
sessions:
- started: '2026-12-24T02:21:18+00:00'
  action: started
  wall_seconds: 1765.2
  returncode: 0
