wall_seconds: 1585.0
sessions:
- started: '2026-12-23T16:32:11+00:00'
  action: started
  wall_seconds: 1585.0
  returncode: 0
