# Sort into two bins: red cylinders and blue cubes arrive in the black rectangle; each goes into the
# bin of its colour. A program branches on the class it sees and picks relative to the object; it
# needs no pose variable (docs/tasks.md). The cell, robot and physics are the study cell's.
# Format: docs/formats/scenario.md; world frame and units as scenarios/dip_or_place.yaml.
version: 1
name: sort_two_bins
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
  - name: rectangle               # where objects arrive
    kind: area
    center: [0.50, 0.05]
    size: [0.16, 0.12]
    line_width: 0.008
  - name: red_bin                 # on the operator's left of the robot (+y)
    kind: container
    center: [0.35, 0.40]
    size: [0.14, 0.14]            # inner extent
    rim_height: 0.08
    wall_thickness: 0.01
    bottom_thickness: 0.01
    colour: [0.75, 0.55, 0.55]     # pale (saturation below the detector's 0.45): never taken for an object
  - name: blue_bin                # on the operator's right (-y)
    kind: container
    center: [0.30, -0.45]
    size: [0.14, 0.14]
    rim_height: 0.08
    wall_thickness: 0.01
    bottom_thickness: 0.01
    colour: [0.55, 0.60, 0.75]     # pale, as the red bin

object_classes:
  - name: red
    role: into_red_bin
    shape: cylinder
    size: [0.04, 0.06]            # diameter, height
    mass: 0.08
    colour: [0.85, 0.10, 0.10]
    friction: 0.8
    symmetry: {continuous: true}
  - name: blue
    role: into_blue_bin
    shape: box
    size: [0.04, 0.04, 0.04]
    mass: 0.06
    colour: [0.10, 0.20, 0.90]
    friction: 0.8
    symmetry: {continuous: false, period: 1.5707963267948966}

roles:
  - {name: into_red_bin, kind: deliver_into, fixture: red_bin}
  - {name: into_blue_bin, kind: deliver_into, fixture: blue_bin}

arrivals:
  area: rectangle
  mode: list
  sequence: [red, blue, red, blue, blue, red]
  position_range: [0.02, 0.02]
  yaw_range: [-0.3, 0.3]
  first_delay: 0.5
  delay: 1.0

attendant:
  remove_returned_dip: true       # no role returns its object here: the attendant only brings the next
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
