wall_seconds: 1945.9
sessions:
- started: '2026-12-21T19:42:53+00:00'
  action: started
  wall_seconds: 1945.9
  returncode: 0
