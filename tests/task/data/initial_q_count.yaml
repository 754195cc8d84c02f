# expect: 4:14: robot.initial_q: expected 7 joint angles, got 3
version: 1
robot:
  initial_q: [0, 0.5, 0]
