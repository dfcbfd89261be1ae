wall_seconds: 1509.4
sessions:
- started: '2026-12-23T15:08:03+00:00'
  action: started
  wall_seconds: 1509.4
  returncode: 0
