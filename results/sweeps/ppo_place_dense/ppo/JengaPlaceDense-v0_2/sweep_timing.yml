wall_seconds: 1727.2
sessions:
- started: '2026-12-21T23:27:39+00:00'
  action: started
  wall_seconds: 1727.2
  returncode: 0
