wall_seconds: 2252.5
sessions:
- started: '2026-12-24T05:10:54+00:00'
  action: started
  wall_seconds: 2252.5
  returncode: 0
