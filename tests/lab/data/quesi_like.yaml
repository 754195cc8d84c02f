# A questionnaire in the form of the paper's QUESI (subscales, mean scoring, items rated 1-5) with
# placeholder items: the lab supplies the real ones (docs/formats/questionnaire.md).
version: 1
id: quesi
title: QUESI-like (placeholder items)
scale: {min: 1, max: 5, low: fully disagree, high: fully agree}
items:
  - {id: w1, text: placeholder W1}
  - {id: w2, text: placeholder W2}
  - {id: z1, text: placeholder Z1}
  - {id: z2, text: placeholder Z2}
  - {id: l1, text: placeholder L1, reverse: true}
subscales:
  - {id: W, title: subjective mental workload, items: [w1, w2]}
  - {id: Z, title: perceived achievement of goals, items: [z1, z2]}
  - {id: L, title: perceived effort of learning, items: [l1]}
score: {total: true, aggregate: mean, source: lab, note: mean of the answered items}
missing: {rule: prorate, max_missing: 1, source: lab}
