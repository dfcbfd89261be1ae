wall_seconds: 382.5
what: recording (if the dataset was missing), replay-buffer seeding and cloning
