# expect: 4:22: physics.solver_iterations: expected an integer, got '50.5'
version: 1
physics:
  solver_iterations: 50.5
