wall_seconds: 853.4
what: recording (if the dataset was missing), replay-buffer seeding and cloning
