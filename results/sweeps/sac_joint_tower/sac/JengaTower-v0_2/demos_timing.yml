wall_seconds: 499.5
what: recording (if the dataset was missing), replay-buffer seeding and cloning
