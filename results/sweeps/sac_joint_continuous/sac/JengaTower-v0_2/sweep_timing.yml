wall_seconds: 4208.9
sessions:
- started: '2026-12-21T10:55:15+00:00'
  action: started
  wall_seconds: 4208.9
  returncode: 0
