wall_seconds: 1763.9
sessions:
- started: '2026-12-24T03:09:34+00:00'
  action: started
  wall_seconds: 1763.9
  returncode: 0
