wall_seconds: 958.1
sessions:
- started: '2026-12-23T18:07:35+00:00'
  action: started
  wall_seconds: 958.1
  returncode: 0
