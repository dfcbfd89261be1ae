wall_seconds: 363.1
what: recording (if the dataset was missing), replay-buffer seeding and cloning
