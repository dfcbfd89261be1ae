wall_seconds: 1713.0
sessions:
- started: '2026-12-24T02:50:44+00:00'
  action: started
  wall_seconds: 1713.0
  returncode: 0
