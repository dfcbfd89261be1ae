num_timesteps: 14654
steps_per_second: 35.4
wall_seconds_this_session: 413.8
