wall_seconds: 3293.6
sessions:
- started: '2026-12-18T17:36:43+00:00'
  action: started
  wall_seconds: 3293.6
  returncode: 0
