wall_seconds: 366.0
sessions:
- started: '2026-12-15T08:20:23+00:00'
  action: started
  wall_seconds: 366.0
  returncode: 0
