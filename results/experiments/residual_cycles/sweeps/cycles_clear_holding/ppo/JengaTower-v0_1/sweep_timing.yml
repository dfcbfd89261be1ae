wall_seconds: 2134.1
sessions:
- started: '2026-12-24T05:10:54+00:00'
  action: started
  wall_seconds: 2134.1
  returncode: 0
