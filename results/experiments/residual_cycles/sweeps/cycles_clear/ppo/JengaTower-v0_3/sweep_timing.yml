wall_seconds: 1883.3
sessions:
- started: '2026-12-24T03:46:46+00:00'
  action: started
  wall_seconds: 1883.3
  returncode: 0
