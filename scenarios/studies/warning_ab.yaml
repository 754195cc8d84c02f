# Design experiment (issue 14): the programmer's restore-before-save warning on vs off, between
# groups. Participant p is in conditions[(p - 1) % 2], so the groups alternate and get the same
# profiles in the same order (quota assignment): 100 participants per group.
# summary.json "conditions" and "comparisons" (difference in mean PAC-U-style level on - off with
# a 95 % bootstrap interval, permutation and Mann-Whitney p-values, and the power of a real study
# with n = 7, 15, 30, 60 per group); the report shows them (docs/study.md "Design experiments").
# Run (about 2 hours on 2 cores; or shard it, docs/running-on-a-cluster.md):
#   ersa study scenarios/studies/warning_ab.yaml --out out/warning_ab --jobs 2
version: 1
name: warning_ab
scenario: ../dip_or_place.yaml
participants: 200
base_seed: 14
population:
  assignment: quota
  # Non-experts, who forget saves: the warning can only matter for them. Each profile is listed
  # twice so that the quota's round-robin (typical, typical, novice, novice, ...) and the
  # alternating conditions cross: each condition gets 50 typical and 50 novice participants (two
  # entries of weight 1 each, not one of weight 2, which would alternate with the conditions).
  profiles:
    - {name: typical, weight: 1}
    - {name: typical, weight: 1}
    - {name: novice, weight: 1}
    - {name: novice, weight: 1}
conditions:
  - name: warning_on
    set: {system.programmer.warn_restore_before_save: "true"}
  - name: warning_off
    set: {system.programmer.warn_restore_before_save: "false"}
test:
  seed: shared
limits: {teach_s: 1800, run_s: 900}
rubric: ../rubric.yaml
