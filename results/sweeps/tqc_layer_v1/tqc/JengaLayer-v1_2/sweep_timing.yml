wall_seconds: 1596.9
sessions:
- started: '2026-12-23T16:05:15+00:00'
  action: started
  wall_seconds: 1596.9
  returncode: 0
