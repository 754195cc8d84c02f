# expect: 5:55: roles[1].fixture: unknown fixture 'shelf' (the scenario's fixtures: rectangle, crosses, container)
version: 1
roles:
  - {name: dip, kind: dip_and_return, fixture: container}
  - {name: place, kind: place_on_first_free, fixture: shelf}
