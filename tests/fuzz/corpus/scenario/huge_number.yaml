version: 1
physics:
  dt: 1e400
