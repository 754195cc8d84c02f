# The sorting task (scenarios/sort_two_bins.yaml) with the paper-calibrated population: each
# participant teaches it once from its plan and runs the taught program on the 8-object test.
# Run:  ersa study scenarios/studies/sort_two_bins.yaml --out out/sort --jobs 2
# Format: docs/formats/study.md
version: 1
name: sort_two_bins
scenario: ../sort_two_bins.yaml
participants: 40
base_seed: 2027
population:
  assignment: quota
  profiles:
    - {name: expert, weight: 1}
    - {name: typical, weight: 2}
    - {name: novice, weight: 1}
test:
  seed: shared
  schedule: ../schedules/sort_two_bins_mixed8.yaml
limits:
  teach_s: 1200
  run_s: 900
rubric: ../rubric.yaml
