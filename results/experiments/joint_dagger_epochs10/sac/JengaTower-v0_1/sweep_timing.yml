wall_seconds: 2693.4
sessions:
- started: '2026-12-18T08:27:23+00:00'
  action: started
  wall_seconds: 2693.4
  returncode: 0
