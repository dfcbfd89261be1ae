wall_seconds: 1826.6
sessions:
- started: '2026-12-24T03:48:26+00:00'
  action: started
  wall_seconds: 1826.6
  returncode: 0
