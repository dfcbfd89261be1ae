wall_seconds: 782.3
sessions:
- started: '2026-12-21T23:34:24+00:00'
  action: started
  wall_seconds: 782.3
  returncode: 0
