wall_seconds: 2774.8
sessions:
- started: '2026-12-18T09:16:26+00:00'
  action: started
  wall_seconds: 2774.8
  returncode: 0
