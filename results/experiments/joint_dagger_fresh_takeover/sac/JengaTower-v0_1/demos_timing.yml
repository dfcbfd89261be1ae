wall_seconds: 201.8
what: recording (if the dataset was missing), replay-buffer seeding and cloning
