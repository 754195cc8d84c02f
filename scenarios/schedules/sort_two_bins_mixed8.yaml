# Test schedule of scenarios/sort_two_bins.yaml: 8 arrivals of both classes in an order the plan
# did not teach them in (two of a class in a row). Format: docs/running.md ("Schedules").
version: 1
sequence: [blue, red, red, blue, blue, red, blue, red]
