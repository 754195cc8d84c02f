# expect: 7:5: fixtures[3]: fixture 'bin' overlaps the arrival rectangle
version: 1
fixtures:
  - {name: rectangle, kind: area, center: [0.50, 0.05], size: [0.16, 0.12]}
  - {name: crosses, kind: marks, positions: [[0.30, -0.30]]}
  - {name: container, kind: container, center: [0.35, 0.40], size: [0.14, 0.14]}
  - {name: bin, kind: container, center: [0.50, 0.12], size: [0.10, 0.10]}
