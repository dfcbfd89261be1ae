wall_seconds: 2797.5
sessions:
- started: '2026-12-24T08:02:33+00:00'
  action: started
  wall_seconds: 2797.5
  returncode: 0
