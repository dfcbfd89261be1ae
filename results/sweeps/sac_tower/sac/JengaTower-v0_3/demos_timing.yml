wall_seconds: 423.6
what: recording (if the dataset was missing), replay-buffer seeding and cloning
