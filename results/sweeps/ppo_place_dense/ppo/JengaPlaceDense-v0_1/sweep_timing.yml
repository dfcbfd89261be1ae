wall_seconds: 1724.6
sessions:
- started: '2026-12-21T22:58:46+00:00'
  action: started
  wall_seconds: 1724.6
  returncode: 0
