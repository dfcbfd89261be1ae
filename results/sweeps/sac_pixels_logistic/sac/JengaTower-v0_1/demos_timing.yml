wall_seconds: 2540.7
what: recording (if the dataset was missing), replay-buffer seeding and cloning
