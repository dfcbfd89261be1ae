wall_seconds: 2731.3
sessions:
- started: '2026-12-24T00:35:04+00:00'
  action: started
  wall_seconds: 2731.3
  returncode: 0
