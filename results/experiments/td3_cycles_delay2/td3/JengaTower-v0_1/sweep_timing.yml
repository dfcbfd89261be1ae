wall_seconds: 2009.0
sessions:
- started: '2026-12-24T10:35:19+00:00'
  action: started
  wall_seconds: 2009.0
  returncode: 0
