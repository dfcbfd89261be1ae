wall_seconds: 1629.0
what: recording (if the dataset was missing), replay-buffer seeding and cloning
