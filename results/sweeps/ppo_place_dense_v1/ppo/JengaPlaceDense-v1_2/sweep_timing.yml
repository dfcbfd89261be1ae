wall_seconds: 1009.2
sessions:
- started: '2026-12-22T00:20:35+00:00'
  action: started
  wall_seconds: 1009.2
  returncode: 0
