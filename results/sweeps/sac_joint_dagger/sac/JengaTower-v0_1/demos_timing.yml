wall_seconds: 908.0
what: recording (if the dataset was missing), replay-buffer seeding and cloning
