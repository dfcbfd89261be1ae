wall_seconds: 194.7
what: recording (if the dataset was missing), replay-buffer seeding and cloning
