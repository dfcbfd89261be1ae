wall_seconds: 163.0
what: recording (if the dataset was missing), replay-buffer seeding and cloning
