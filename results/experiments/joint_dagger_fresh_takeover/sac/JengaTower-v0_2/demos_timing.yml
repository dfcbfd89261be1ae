wall_seconds: 206.7
what: recording (if the dataset was missing), replay-buffer seeding and cloning
