wall_seconds: 774.8
sessions:
- started: '2026-12-21T19:16:03+00:00'
  action: started
  wall_seconds: 774.8
  returncode: 0
