wall_seconds: 2345.2
sessions:
- started: '2026-12-23T23:27:24+00:00'
  action: started
  wall_seconds: 2345.2
  returncode: 0
