wall_seconds: 857.8
what: recording (if the dataset was missing), replay-buffer seeding and cloning
