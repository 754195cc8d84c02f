# The study cell of Sauer & Henrich (RAAD 2021): objects of two classes arrive in a black
# rectangle; a dip object is dipped into the green container and put back where it was picked up,
# a place object goes to the first free cross counted from the right.
# Format: docs/formats/scenario.md. World frame: origin at the robot base on the table top,
# x away from the robot towards the operator, z up; the operator's right is +y. SI units, radians.
version: 1
name: dip_or_place
random_seed: 1

table:
  center: [0.30, -0.05]
  size: [1.0, 1.2]
  thickness: 0.05
  friction: 0.5

robot:
  urdf: robot/lwr4_2f85.urdf      # relative to the repository's assets/
  base: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
  initial_q: [0.0, 0.5, 0.0, -1.4, 0.0, 1.24, 0.0]
  pad_friction: 1.5
  grip_force: 30.0                # N; 20-40 N holds, 100 N makes grasps slip
  finger_speed: 0.05              # m/s per finger

# The fixed parts of the cell, by name: the task's roles, its arrivals and the plan's places refer
# to them (docs/tasks.md). Kinds: area (tape on the table), marks (a row of crosses), container.
fixtures:
  - name: rectangle               # the black arrival rectangle
    kind: area
    center: [0.50, 0.05]
    size: [0.16, 0.12]            # outer extent of the tape
    line_width: 0.008
  - name: crosses                 # right to left: mark 0 (y = -0.30) is the rightmost cross
    kind: marks
    positions: [[0.30, -0.30], [0.30, -0.40], [0.30, -0.50], [0.30, -0.60]]
    mark_size: 0.05
    line_width: 0.005
    occupied: []
    occupied_class: place
  - name: container               # the green container
    kind: container
    center: [0.35, 0.40]
    size: [0.14, 0.14]            # inner extent
    rim_height: 0.10
    wall_thickness: 0.01
    bottom_thickness: 0.01
    colour: [0.10, 0.65, 0.20]

object_classes:
  - name: dip
    role: dip
    shape: cylinder
    size: [0.04, 0.06]            # diameter, height
    mass: 0.08
    colour: [0.85, 0.10, 0.10]
    friction: 0.8
    symmetry: {continuous: true}
  - name: place
    role: place
    shape: box
    size: [0.04, 0.04, 0.04]
    mass: 0.06
    colour: [0.10, 0.20, 0.90]
    friction: 0.8
    symmetry: {continuous: false, period: 1.5707963267948966}   # a cube repeats every 90 deg

# What the task does with each class's objects: a registered rule kind over a fixture.
roles:
  - name: dip                     # dipped into the container and put back where it was picked up
    kind: dip_and_return
    fixture: container
    depth: 0.03                   # the bottom at least this far below the rim
  - name: place                   # on the first free cross from the right
    kind: place_on_first_free
    fixture: crosses

arrivals:
  area: rectangle
  mode: list
  sequence: [dip, place, dip, place, place, dip]
  position_range: [0.02, 0.02]    # half-widths of the offset from the rectangle's centre
  yaw_range: [-0.3, 0.3]
  first_delay: 0.5
  delay: 1.0

attendant:
  remove_returned_dip: true
  gripper_clear_distance: 0.08
  lift_height: 0.02
  settle_time: 0.3

physics:
  dt: 0.001
  solver_iterations: 50
  # Speed settings, the defaults: bodies at rest sleep, quiet steps are skipped, and a step where
  # the gripper touches nothing is one Bullet step of 2 dt with 10 iterations.
  # docs/performance.md ("Against the reference stepping") has the proof that they change no
  # outcome; the reference stepping (every dt a full step of 50 iterations) is
  # --set physics.object_sleeping=false --set physics.skip_quiet=false
  # --set physics.solver_residual=0 --set physics.free_solver_iterations=0
  # --set physics.free_step_factor=1 --set physics.grasp_lock=false.
  # The grasp lock (docs/physics.md#grasp-lock): a settled grasp touching nothing else is one fixed
  # constraint instead of the pads' contacts; on because its paired study
  # (scenarios/studies/grasp_lock_paired.yaml) gives the same outcome for all 40 persons in half
  # the teaching time, and every physics acceptance test passes with it (docs/performance.md).
  object_sleeping: true
  skip_quiet: true
  solver_residual: 1.0e-10
  free_solver_iterations: 10
  free_step_factor: 2
  grasp_lock: true
  grasp_lock_delay: 0.1
  grasp_lock_load: 0.5
  erp2: 0.2
  friction_erp: 0.2
  collision_margin: 0.001
  restitution: 0.0
  rolling_friction: 0.002
  spinning_friction: 0.002
  warm_starting: true
  friction_anchors: true
  gravity: [0, 0, -9.81]

cameras: []
