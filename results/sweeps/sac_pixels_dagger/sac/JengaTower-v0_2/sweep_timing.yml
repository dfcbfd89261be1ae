wall_seconds: 2755.2
sessions:
- started: '2026-12-24T08:02:33+00:00'
  action: started
  wall_seconds: 2755.2
  returncode: 0
