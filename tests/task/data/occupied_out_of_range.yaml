# expect: 4:17: crosses.occupied[1]: no cross with index 4 (there are 4)
version: 1
crosses:
  occupied: [0, 4]
