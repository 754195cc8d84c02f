# expect: 4:7: physics.dt: expected a number, got 'fast'
version: 1
physics:
  dt: fast
