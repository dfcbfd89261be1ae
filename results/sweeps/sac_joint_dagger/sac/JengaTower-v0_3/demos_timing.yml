wall_seconds: 456.9
what: recording (if the dataset was missing), replay-buffer seeding and cloning
