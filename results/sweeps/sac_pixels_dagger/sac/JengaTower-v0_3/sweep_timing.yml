wall_seconds: 2899.4
sessions:
- started: '2026-12-24T08:48:28+00:00'
  action: started
  wall_seconds: 2899.4
  returncode: 0
