wall_seconds: 3813.6
sessions:
- started: '2026-12-18T14:47:47+00:00'
  action: started
  wall_seconds: 3813.6
  returncode: 0
