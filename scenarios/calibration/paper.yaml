# Calibration of the simulated participants to the paper's user study (Sauer & Henrich; seven
# participants, October 2020): `ersa calibrate scenarios/calibration/paper.yaml --out out/calib --jobs 2`
# writes out/calib/paper_population.yaml and out/calib/fit_report.md (the same command with
# --population scenarios/studies/paper_population.yaml ships the fit; docs/study.md
# "Calibration"). Format: docs/formats/calibration.md.
version: 1
name: paper
study: paper_base.yaml
parameters:
  - key: recovery.ask_probability
    range: [0.0, 0.25]
    initial: 0.06
    spread: 0.03
    doc: "questions to the researcher: per step, asks first (the paper: frequent questions and hints)"
  - key: errors.forgot_save
    range: [0.05, 0.8]
    initial: 0.35
    spread: 0.1
    doc: "per save step, the twist is left out (the paper: the most frequent error)"
design:
  rounds: 2
  points_per_round: 4
  participants: 30
  seed: 7001
  shrink: 0.5
  prior_weight: 0.05
  check: true
targets:
  mean_level:
    value: 2.43
    n: 7
    tolerance: 0.2
    source: "paper: PAC-U mean 2.43 of 5, seven participants"
  hint_share:
    min: 0.5
    source: "paper: \"frequent questions posed at or hints requested from the researcher\", \"requesting hints multiple times\""
  error_ranking:
    order: [forgot_save, wrong_link]
    among: [forgot_save, wrong_link, forgot_branch]
    source: "paper: forgetting to save was the most frequent error; participants struggled deciding which states to link. Botched gestures are left out (an interaction slip, not a programming error; the project's reading)"
  finished:
    min: 1.0
    source: "paper: all seven programmed the task (the session limit of the plan, 1500 s simulated)"
# No teaching-time target: the paper gives no times and no other source gives them for this way of
# programming, so the simulated teaching time is reported (fit report, study summaries), not fitted.
assumptions:
  - measure: hints
    range: [2, 8]
    source: "project's assumption: 'multiple times' read as a median of 2 to 8 hints"
output:
  population: ../studies/paper_population.yaml
  name: paper_population
  participants: 200
  base_seed: 7002
