# expect: 4:34: fixtures[0].rim_height: a marks fixture has no field 'rim_height' (its own: positions, mark_size, line_width, occupied, occupied_class)
version: 1
fixtures:
  - {name: crosses, kind: marks, rim_height: 0.1, positions: [[0.3, -0.3]]}
