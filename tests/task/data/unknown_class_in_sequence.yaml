# expect: 4:19: arrivals.sequence[1]: unknown object class 'sphere'
version: 1
arrivals:
  sequence: [dip, sphere]
