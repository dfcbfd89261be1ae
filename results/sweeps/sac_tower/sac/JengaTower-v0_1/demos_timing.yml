wall_seconds: 368.9
what: recording (if the dataset was missing), replay-buffer seeding and cloning
