wall_seconds: 1133.3
what: recording (if the dataset was missing), replay-buffer seeding and cloning
