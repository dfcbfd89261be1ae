wall_seconds: 1635.3
sessions:
- started: '2026-12-21T22:16:46+00:00'
  action: started
  wall_seconds: 1635.3
  returncode: 0
