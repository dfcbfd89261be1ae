wall_seconds: 2307.7
what: recording (if the dataset was missing), replay-buffer seeding and cloning
