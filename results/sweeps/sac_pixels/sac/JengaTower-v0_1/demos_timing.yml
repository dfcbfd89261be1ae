wall_seconds: 2196.2
what: recording (if the dataset was missing), replay-buffer seeding and cloning
