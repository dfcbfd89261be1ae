wall_seconds: 496.1
what: recording (if the dataset was missing), replay-buffer seeding and cloning
