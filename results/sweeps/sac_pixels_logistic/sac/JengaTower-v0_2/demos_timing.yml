wall_seconds: 2283.4
what: recording (if the dataset was missing), replay-buffer seeding and cloning
