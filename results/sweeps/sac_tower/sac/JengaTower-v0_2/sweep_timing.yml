wall_seconds: 742.0
sessions:
- started: '2026-12-18T16:57:04+00:00'
  action: started
  wall_seconds: 742.0
  returncode: 0
