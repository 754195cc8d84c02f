# As accept.yaml, with participant 2's teach process killed by SIGSEGV after 0.5 s
# (fault injection, docs/formats/study.md "debug").
version: 1
name: accept_crash
scenario: ../../../scenarios/dip_or_place.yaml
participants: 3
base_seed: 8
population:
  profiles: [expert]
limits: {teach_s: 600, run_s: 600}
debug:
  crash_participants: [2]
  crash_after_s: 0.5
