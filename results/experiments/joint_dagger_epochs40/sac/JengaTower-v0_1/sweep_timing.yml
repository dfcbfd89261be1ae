wall_seconds: 3143.7
sessions:
- started: '2026-12-18T09:16:26+00:00'
  action: started
  wall_seconds: 3143.7
  returncode: 0
