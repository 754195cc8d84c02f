# Test schedule of scenarios/two_baths.yaml: 8 arrivals, a green one first (a program whose green
# branch restores a pose only the red branch saves fails on it at once). Format: docs/running.md.
version: 1
sequence: [green, red, green, green, red, red, green, red]
