wall_seconds: 4846.4
sessions:
- started: '2026-12-18T13:38:10+00:00'
  action: started
  wall_seconds: 4846.4
  returncode: 0
