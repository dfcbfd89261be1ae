wall_seconds: 826.7
what: recording (if the dataset was missing), replay-buffer seeding and cloning
