# expect: 5:64: roles[1].depth: a place_on_first_free role has no parameter 'depth' (it has none)
version: 1
roles:
  - {name: dip, kind: dip_and_return, fixture: container}
  - {name: place, kind: place_on_first_free, fixture: crosses, depth: 0.02}
