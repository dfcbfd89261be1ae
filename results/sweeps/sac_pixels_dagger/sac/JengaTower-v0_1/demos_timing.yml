wall_seconds: 897.5
what: recording (if the dataset was missing), replay-buffer seeding and cloning
