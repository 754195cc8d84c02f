# Test schedule: 8 arrivals of both classes, cross 1 (second from the right) occupied at the
# start, so the place loop has to skip it. Format: docs/running.md ("Schedules").
version: 1
sequence: [dip, place, dip, place, dip, dip, place, dip]
occupied: [1]
