wall_seconds: 388.4
sessions:
- started: '2026-12-15T08:26:29+00:00'
  action: started
  wall_seconds: 388.4
  returncode: 0
