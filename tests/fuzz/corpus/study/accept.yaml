# Acceptance study of tests/batch/study_acceptance.sh: small, so the suite stays within minutes.
version: 1
name: accept
scenario: ../../../scenarios/dip_or_place.yaml
participants: 4
base_seed: 8
population:
  profiles:
    - {name: expert, weight: 1}
    - {name: novice, weight: 1}
test:
  seed: shared
limits: {teach_s: 600, run_s: 600}
rubric: ../../../scenarios/rubric.yaml
