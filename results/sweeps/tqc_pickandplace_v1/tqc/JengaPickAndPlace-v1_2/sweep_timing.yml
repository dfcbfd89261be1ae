wall_seconds: 1793.8
sessions:
- started: '2026-12-23T15:33:19+00:00'
  action: started
  wall_seconds: 1793.8
  returncode: 0
