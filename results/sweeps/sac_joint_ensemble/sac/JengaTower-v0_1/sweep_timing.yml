wall_seconds: 3178.9
sessions:
- started: '2026-12-20T12:11:41+00:00'
  action: started
  wall_seconds: 3178.9
  returncode: 0
