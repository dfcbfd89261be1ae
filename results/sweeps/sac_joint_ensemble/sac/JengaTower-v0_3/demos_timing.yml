wall_seconds: 678.3
what: recording (if the dataset was missing), replay-buffer seeding and cloning
