wall_seconds: 393.3
what: recording (if the dataset was missing), replay-buffer seeding and cloning
