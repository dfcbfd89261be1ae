wall_seconds: 1029.8
what: recording (if the dataset was missing), replay-buffer seeding and cloning
