wall_seconds: 1558.2
sessions:
- started: '2026-12-23T19:31:56+00:00'
  action: started
  wall_seconds: 1558.2
  returncode: 0
