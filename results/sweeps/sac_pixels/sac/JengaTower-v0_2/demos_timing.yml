wall_seconds: 2214.9
what: recording (if the dataset was missing), replay-buffer seeding and cloning
