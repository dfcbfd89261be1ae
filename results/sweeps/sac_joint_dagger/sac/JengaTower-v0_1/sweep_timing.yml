wall_seconds: 4176.3
sessions:
- started: '2026-12-18T13:38:10+00:00'
  action: started
  wall_seconds: 4176.3
  returncode: 0
