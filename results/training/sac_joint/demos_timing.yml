wall_seconds: 2085.4
what: recording (if the dataset was missing), replay-buffer seeding and cloning
