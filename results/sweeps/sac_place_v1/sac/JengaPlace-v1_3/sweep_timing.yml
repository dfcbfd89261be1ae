wall_seconds: 2222.6
sessions:
- started: '2026-12-23T18:49:05+00:00'
  action: started
  wall_seconds: 2222.6
  returncode: 0
