wall_seconds: 981.4
sessions:
- started: '2026-12-23T18:23:40+00:00'
  action: started
  wall_seconds: 981.4
  returncode: 0
