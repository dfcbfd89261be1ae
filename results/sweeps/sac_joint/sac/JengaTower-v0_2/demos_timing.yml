wall_seconds: 214.7
what: recording (if the dataset was missing), replay-buffer seeding and cloning
