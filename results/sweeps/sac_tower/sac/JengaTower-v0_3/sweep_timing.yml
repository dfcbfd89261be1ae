wall_seconds: 879.0
sessions:
- started: '2026-12-15T08:50:36+00:00'
  action: started
  wall_seconds: 879.0
  returncode: 0
