# expect: fixtures[1].name: duplicate fixture name 'rectangle'
version: 1
fixtures:
  - {name: rectangle, kind: area, center: [0.50, 0.05], size: [0.16, 0.12]}
  - {name: rectangle, kind: area, center: [0.20, 0.25], size: [0.10, 0.10]}
