wall_seconds: 1087.6
sessions:
- started: '2026-12-18T11:59:29+00:00'
  action: started
  wall_seconds: 1087.6
  returncode: 0
