wall_seconds: 412.6
what: recording (if the dataset was missing), replay-buffer seeding and cloning
