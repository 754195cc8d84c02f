# expect: 6:11: object_classes[0].size: a cylinder needs [diameter, height]
version: 1
object_classes:
  - name: can
    shape: cylinder
    size: [0.04, 0.04, 0.06]
