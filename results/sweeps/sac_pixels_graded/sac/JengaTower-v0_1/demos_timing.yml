wall_seconds: 1919.5
what: recording (if the dataset was missing), replay-buffer seeding and cloning
