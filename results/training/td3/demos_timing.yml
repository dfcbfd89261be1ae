wall_seconds: 773.0
what: recording (if the dataset was missing), replay-buffer seeding and cloning
