wall_seconds: 2713.5
sessions:
- started: '2026-12-18T08:27:23+00:00'
  action: started
  wall_seconds: 2713.5
  returncode: 0
