wall_seconds: 2380.9
sessions:
- started: '2026-12-23T18:09:15+00:00'
  action: started
  wall_seconds: 2380.9
  returncode: 0
