wall_seconds: 885.6
sessions:
- started: '2026-12-15T08:35:51+00:00'
  action: started
  wall_seconds: 885.6
  returncode: 0
