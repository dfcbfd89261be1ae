wall_seconds: 1688.6
sessions:
- started: '2026-12-21T23:06:09+00:00'
  action: started
  wall_seconds: 1688.6
  returncode: 0
