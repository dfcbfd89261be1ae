wall_seconds: 757.3
what: recording (if the dataset was missing), replay-buffer seeding and cloning
