wall_seconds: 753.9
sessions:
- started: '2026-12-18T16:44:30+00:00'
  action: started
  wall_seconds: 753.9
  returncode: 0
