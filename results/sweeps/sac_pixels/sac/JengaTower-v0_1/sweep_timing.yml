wall_seconds: 2680.6
sessions:
- started: '2026-12-23T22:04:05+00:00'
  action: started
  wall_seconds: 2680.6
  returncode: 0
