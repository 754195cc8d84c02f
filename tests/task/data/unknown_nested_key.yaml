# expect: 4:3: container.centre: unknown key
version: 1
container:
  centre: [0.35, 0.40]
