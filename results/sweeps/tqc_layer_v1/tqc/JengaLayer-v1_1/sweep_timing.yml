wall_seconds: 1589.0
sessions:
- started: '2026-12-23T16:03:19+00:00'
  action: started
  wall_seconds: 1589.0
  returncode: 0
