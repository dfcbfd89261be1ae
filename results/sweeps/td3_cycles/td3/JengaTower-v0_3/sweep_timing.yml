wall_seconds: 1864.0
sessions:
- started: '2026-12-24T11:44:58+00:00'
  action: started
  wall_seconds: 1864.0
  returncode: 0
