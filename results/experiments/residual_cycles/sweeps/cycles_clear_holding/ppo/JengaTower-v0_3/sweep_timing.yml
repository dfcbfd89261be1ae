wall_seconds: 2024.6
sessions:
- started: '2026-12-24T05:46:28+00:00'
  action: started
  wall_seconds: 2024.6
  returncode: 0
