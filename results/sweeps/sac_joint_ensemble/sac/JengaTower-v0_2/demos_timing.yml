wall_seconds: 817.9
what: recording (if the dataset was missing), replay-buffer seeding and cloning
