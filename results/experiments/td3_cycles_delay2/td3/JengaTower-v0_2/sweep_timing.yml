wall_seconds: 1939.5
sessions:
- started: '2026-12-24T10:35:19+00:00'
  action: started
  wall_seconds: 1939.5
  returncode: 0
