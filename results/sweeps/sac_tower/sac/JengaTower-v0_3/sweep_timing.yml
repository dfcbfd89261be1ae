wall_seconds: 756.7
sessions:
- started: '2026-12-18T17:09:26+00:00'
  action: started
  wall_seconds: 756.7
  returncode: 0
