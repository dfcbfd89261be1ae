wall_seconds: 162.9
what: recording (if the dataset was missing), replay-buffer seeding and cloning
