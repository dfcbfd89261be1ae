wall_seconds: 2514.3
sessions:
- started: '2026-12-23T23:27:29+00:00'
  action: started
  wall_seconds: 2514.3
  returncode: 0
