wall_seconds: 1631.1
sessions:
- started: '2026-12-21T22:16:46+00:00'
  action: started
  wall_seconds: 1631.1
  returncode: 0
