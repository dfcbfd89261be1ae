wall_seconds: 375.4
what: recording (if the dataset was missing), replay-buffer seeding and cloning
