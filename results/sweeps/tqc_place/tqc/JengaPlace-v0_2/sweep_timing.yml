wall_seconds: 3224.1
sessions:
- started: '2026-12-18T17:36:43+00:00'
  action: started
  wall_seconds: 3224.1
  returncode: 0
