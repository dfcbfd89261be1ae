wall_seconds: 154.9
what: recording (if the dataset was missing), replay-buffer seeding and cloning
