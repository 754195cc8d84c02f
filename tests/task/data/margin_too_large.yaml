# expect: 4:21: physics.collision_margin: must lie in (0, 0.01] m
version: 1
physics:
  collision_margin: 0.04
