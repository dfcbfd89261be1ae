wall_seconds: 330.7
what: recording (if the dataset was missing), replay-buffer seeding and cloning
