wall_seconds: 1879.6
sessions:
- started: '2026-12-23T18:56:53+00:00'
  action: started
  wall_seconds: 1879.6
  returncode: 0
