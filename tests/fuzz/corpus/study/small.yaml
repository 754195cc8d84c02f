# A small study: 6 simulated participants, half expert, half novice, each teaching the
# dip-or-place task once and then running the taught program on the same 8-object test.
# Run:  ersa study scenarios/studies/small.yaml --out out/small --jobs 2
# Format: docs/formats/study.md
version: 1
name: small
scenario: ../dip_or_place.yaml
participants: 6
base_seed: 2020
population:
  assignment: quota          # balanced by weight, alternating: expert, novice, expert, ...
  profiles:
    - {name: expert, weight: 1}
    - {name: novice, weight: 1}
test:
  seed: shared               # every participant faces the same arrivals (as in the real study)
limits:
  teach_s: 1200              # CPU seconds before a participant's teach process is killed
  run_s: 900
rubric: ../rubric.yaml
