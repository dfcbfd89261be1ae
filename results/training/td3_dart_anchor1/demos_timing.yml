wall_seconds: 155.8
what: recording (if the dataset was missing), replay-buffer seeding and cloning
