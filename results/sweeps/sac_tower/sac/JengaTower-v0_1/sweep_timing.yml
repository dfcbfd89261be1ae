wall_seconds: 886.5
sessions:
- started: '2026-12-15T08:18:39+00:00'
  action: started
  wall_seconds: 886.5
  returncode: 0
