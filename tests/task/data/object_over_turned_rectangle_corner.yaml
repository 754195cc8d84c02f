# expect: 7:19: arrivals.position_range: an object of class 'place' could arrive (partly) outside the arrival rectangle (offset + footprint radius
version: 1
arrival_rectangle:
  size: [0.16, 0.12]
  yaw: 0.7853981633974483
arrivals:
  position_range: [0.04, 0.04]
