# expect: 4:19: arrivals.position_range: an object of class 'dip' could arrive (partly) outside the arrival rectangle
version: 1
arrivals:
  position_range: [0.07, 0.02]
