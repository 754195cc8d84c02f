# expect: 4:11: container.center: expected a list of 2 values
version: 1
container:
  center: [0.35]
