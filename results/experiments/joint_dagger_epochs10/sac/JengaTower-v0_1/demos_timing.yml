wall_seconds: 161.0
what: recording (if the dataset was missing), replay-buffer seeding and cloning
