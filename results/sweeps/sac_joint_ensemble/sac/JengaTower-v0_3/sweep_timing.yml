wall_seconds: 2881.2
sessions:
- started: '2026-12-20T13:04:40+00:00'
  action: started
  wall_seconds: 2881.2
  returncode: 0
