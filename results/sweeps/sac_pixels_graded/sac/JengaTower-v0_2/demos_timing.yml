wall_seconds: 2082.5
what: recording (if the dataset was missing), replay-buffer seeding and cloning
