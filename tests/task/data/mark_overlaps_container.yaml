# expect: fixtures[1].positions[0]: mark 0 of 'row' overlaps the container
version: 1
fixtures:
  - {name: rectangle, kind: area, center: [0.50, 0.05], size: [0.16, 0.12]}
  - {name: row, kind: marks, positions: [[0.35, 0.40]]}
  - {name: container, kind: container, center: [0.35, 0.40], size: [0.14, 0.14]}
roles:
  - {name: dip, kind: dip_and_return, fixture: container}
  - {name: place, kind: place_on_first_free, fixture: row}
