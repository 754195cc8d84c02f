# The raw NASA Task Load Index (format: docs/formats/questionnaire.md): the six rating scales of
# Hart & Staveland (1988) without the pairwise weighting ("raw TLX", Hart 2006). Each scale is
# rated 0-100 in steps of 5 (the paper form's 21 marks); the overall workload is their mean.
version: 1
id: nasa_tlx
title: NASA Task Load Index (raw TLX)
instructions: >-
  Rate the task you just did on each of the six scales. Higher is more demanding, except on
  Performance, where the left end is perfect and the right end is failure.
citation: >-
  Hart, S. G. & Staveland, L. E. (1988). Development of NASA-TLX (Task Load Index): results of
  empirical and theoretical research. In P. A. Hancock & N. Meshkati (Eds.), Human Mental Workload
  (pp. 139-183). North-Holland. Raw TLX: Hart, S. G. (2006). NASA-Task Load Index (NASA-TLX); 20
  years later. Proceedings of the HFES Annual Meeting, 50(9), 904-908.
scale: {min: 0, max: 100, step: 5, low: Very low, high: Very high}
items:
  - {id: mental, text: "Mental demand: how mentally demanding was the task?"}
  - {id: physical, text: "Physical demand: how physically demanding was the task?"}
  - {id: temporal, text: "Temporal demand: how hurried or rushed was the pace of the task?"}
  - {id: performance, low: Perfect, high: Failure, text: "Performance: how successful were you in accomplishing what you were asked to do?"}
  - {id: effort, text: "Effort: how hard did you have to work to accomplish your level of performance?"}
  - {id: frustration, text: "Frustration: how insecure, discouraged, irritated, stressed and annoyed were you?"}
subscales:
  - {id: mental, title: Mental demand, items: [mental]}
  - {id: physical, title: Physical demand, items: [physical]}
  - {id: temporal, title: Temporal demand, items: [temporal]}
  - {id: performance, title: Performance, items: [performance]}
  - {id: effort, title: Effort, items: [effort]}
  - {id: frustration, title: Frustration, items: [frustration]}
score:
  # Raw TLX: the unweighted mean of the six ratings (Hart 2006). The ratings are already keyed
  # so that higher is more workload (Performance runs from perfect to failure): no reverse items.
  total: true
  aggregate: mean
  source: published
  note: Hart (2006), raw TLX = mean of the six subscale ratings
missing:
  # NASA publishes no rule for a scale left blank: this project scores no total then (the lab's
  # choice); the subscales that were rated keep their scores.
  rule: none
  source: lab
  note: no published rule; a blank scale leaves the overall score empty
