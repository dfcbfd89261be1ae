wall_seconds: 232.7
what: recording (if the dataset was missing), replay-buffer seeding and cloning
