# The two-baths task (scenarios/two_baths.yaml) with a mixed population: each participant teaches
# it once from its plan and runs the taught program on the 8-object test.
# Run:  ersa study scenarios/studies/two_baths.yaml --out out/two_baths --jobs 2
# Format: docs/formats/study.md
version: 1
name: two_baths
scenario: ../two_baths.yaml
participants: 40
base_seed: 2031
population:
  assignment: quota
  profiles:
    - {name: expert, weight: 1}
    - {name: typical, weight: 2}
    - {name: novice, weight: 1}
test:
  seed: shared
  schedule: ../schedules/two_baths_mixed8.yaml
limits:
  teach_s: 1200
  run_s: 900
rubric: ../rubric.yaml
