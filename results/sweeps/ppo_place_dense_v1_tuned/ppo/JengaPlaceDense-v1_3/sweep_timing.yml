wall_seconds: 990.4
sessions:
- started: '2026-12-23T18:40:09+00:00'
  action: started
  wall_seconds: 990.4
  returncode: 0
