wall_seconds: 1620.9
sessions:
- started: '2026-12-18T12:17:06+00:00'
  action: started
  wall_seconds: 1620.9
  returncode: 0
