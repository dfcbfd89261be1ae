wall_seconds: 1028.8
what: recording (if the dataset was missing), replay-buffer seeding and cloning
