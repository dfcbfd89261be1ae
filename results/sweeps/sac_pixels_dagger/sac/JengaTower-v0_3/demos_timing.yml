wall_seconds: 838.7
what: recording (if the dataset was missing), replay-buffer seeding and cloning
