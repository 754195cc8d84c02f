# expect: 5:12: object_classes[0].shape: expected 'box', 'cylinder', got 'sphere'
version: 1
object_classes:
  - name: ball
    shape: sphere
