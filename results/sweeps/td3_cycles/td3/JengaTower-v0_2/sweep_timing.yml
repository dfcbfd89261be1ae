wall_seconds: 1994.4
sessions:
- started: '2026-12-24T11:12:45+00:00'
  action: started
  wall_seconds: 1994.4
  returncode: 0
