wall_seconds: 442.9
what: recording (if the dataset was missing), replay-buffer seeding and cloning
