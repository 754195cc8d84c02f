# expect: 4:30: crosses.positions[1]: cross 1 lies off the table
version: 1
crosses:
  positions: [[0.30, -0.30], [0.30, -0.90]]
