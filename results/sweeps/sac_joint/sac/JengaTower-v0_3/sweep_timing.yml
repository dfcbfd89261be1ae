wall_seconds: 329.6
sessions:
- started: '2026-12-15T08:32:58+00:00'
  action: started
  wall_seconds: 329.6
  returncode: 0
