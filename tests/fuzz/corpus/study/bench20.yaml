# The batch benchmark of docs/study.md: 20 participants in the study's proportions.
#   time ersa study scenarios/studies/bench20.yaml --out out/bench20 --jobs 2
version: 1
name: bench20
scenario: ../dip_or_place.yaml
participants: 20
base_seed: 20
population:
  profiles:
    - {name: expert, weight: 1}
    - {name: typical, weight: 2}
    - {name: novice, weight: 1}
test:
  seed: shared
limits: {teach_s: 1800, run_s: 900}
rubric: ../rubric.yaml
