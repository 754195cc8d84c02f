# expect: 4:14: container.dip_depth: must lie between 0 and the inner depth (0.09 m)
version: 1
container:
  dip_depth: 0.12
