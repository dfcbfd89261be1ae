wall_seconds: 1874.8
sessions:
- started: '2026-12-21T19:42:53+00:00'
  action: started
  wall_seconds: 1874.8
  returncode: 0
