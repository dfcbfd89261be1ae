wall_seconds: 169.2
what: recording (if the dataset was missing), replay-buffer seeding and cloning
