# PAC-U-style programming level of one session (0-5). THE PROJECT'S OWN ASSUMPTION: MINERIC's
# exact PAC-U levels are not public. Documented in docs/scoring.md (the default equals this file).
# Rows are tried in order; the first whose program quality matches and whose max_hints is not
# exceeded gives the level (no max_hints: any number). Program quality comes from the task
# checker on the test schedule: correct = every scheduled object correct; partial = every object
# of at least one class correct; none otherwise. Undo-based self-corrections are reported beside
# the level, not part of it.
version: 1
label: "project's own assumption: MINERIC's exact PAC-U levels are not public"
levels:
  - {level: 5, program: correct, max_hints: 0}
  - {level: 4, program: correct, max_hints: 1}
  - {level: 3, program: correct, max_hints: 3}
  - {level: 2, program: correct}
  - {level: 1, program: partial}
  - {level: 0, program: none}
