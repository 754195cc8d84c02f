# expect: 4:23: roles[0].kind: expected 'dip_and_return', 'place_on_first_free', 'deliver_into', got 'juggle'
version: 1
roles:
  - {name: dip, kind: juggle, fixture: container}
