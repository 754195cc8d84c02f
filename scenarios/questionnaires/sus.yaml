# The System Usability Scale (format: docs/formats/questionnaire.md). Items, scale and scoring as
# published by Brooke (1996); the scale is free to use with its source cited.
version: 1
id: sus
title: System Usability Scale (SUS)
instructions: >-
  For each statement, mark how much you agree with it about the system you just used. Answer
  every item; if you cannot decide, mark the middle of the scale.
citation: >-
  Brooke, J. (1996). SUS: a "quick and dirty" usability scale. In P. W. Jordan, B. Thomas,
  B. A. Weerdmeester & I. L. McClelland (Eds.), Usability Evaluation in Industry (pp. 189-194).
  Taylor & Francis.
scale: {min: 1, max: 5, step: 1, low: Strongly disagree, high: Strongly agree}
items:
  - {id: sus01, text: I think that I would like to use this system frequently.}
  - {id: sus02, reverse: true, text: I found the system unnecessarily complex.}
  - {id: sus03, text: I thought the system was easy to use.}
  - {id: sus04, reverse: true, text: I think that I would need the support of a technical person to be able to use this system.}
  - {id: sus05, text: I found the various functions in this system were well integrated.}
  - {id: sus06, reverse: true, text: I thought there was too much inconsistency in this system.}
  - {id: sus07, text: I would imagine that most people would learn to use this system very quickly.}
  - {id: sus08, reverse: true, text: I found the system very cumbersome to use.}
  - {id: sus09, text: I felt very confident using the system.}
  - {id: sus10, reverse: true, text: I needed to learn a lot of things before I could get going with this system.}
score:
  # Odd items contribute answer - 1, even items 5 - answer; the sum times 2.5 gives 0..100.
  total: true
  aggregate: sum
  from_min: true
  factor: 2.5
  source: published
  note: Brooke (1996)
missing:
  # "If a respondent feels that they cannot respond to a particular item, they should mark the
  # centre point of the scale" (Brooke 1996): an unanswered item counts as 3.
  rule: midpoint
  source: published
  note: Brooke (1996), the centre point for an item not answered
