wall_seconds: 2988.4
sessions:
- started: '2026-12-24T00:34:58+00:00'
  action: started
  wall_seconds: 2988.4
  returncode: 0
