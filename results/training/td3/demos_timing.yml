wall_seconds: 211.3
what: recording (if the dataset was missing), replay-buffer seeding and cloning
