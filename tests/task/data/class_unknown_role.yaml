# expect: 5:11: object_classes[0].role: unknown role 'sort' (the scenario's roles: dip, place)
version: 1
object_classes:
  - name: dip
    role: sort
    shape: cylinder
    size: [0.04, 0.06]
    mass: 0.08
