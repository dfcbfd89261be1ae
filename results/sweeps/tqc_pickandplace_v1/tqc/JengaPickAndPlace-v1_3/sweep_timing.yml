wall_seconds: 1769.4
sessions:
- started: '2026-12-23T15:35:40+00:00'
  action: started
  wall_seconds: 1769.4
  returncode: 0
