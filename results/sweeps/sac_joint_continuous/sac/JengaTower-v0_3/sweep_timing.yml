wall_seconds: 4206.1
sessions:
- started: '2026-12-21T12:05:09+00:00'
  action: started
  wall_seconds: 4206.1
  returncode: 0
