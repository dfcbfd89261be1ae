wall_seconds: 3921.4
sessions:
- started: '2026-12-18T10:37:10+00:00'
  action: started
  wall_seconds: 3921.4
  returncode: 0
