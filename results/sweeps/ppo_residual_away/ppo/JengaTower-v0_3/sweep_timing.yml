wall_seconds: 1822.2
sessions:
- started: '2026-12-21T20:14:07+00:00'
  action: started
  wall_seconds: 1822.2
  returncode: 0
