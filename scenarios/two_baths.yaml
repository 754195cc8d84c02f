# Two baths: red and green cylinders arrive in the black rectangle; a red one is dipped into bath A,
# a green one into bath B, and each is put back where it was picked up. Each branch saves the
# pickup pose in a pose variable and restores it for the return; the two branches share the
# variable. A green case taught without its save still moves while teaching (the variable holds
# the last red pickup), so only the restore-before-save warning tells a participant at once that
# the green branch restores a pose no green path saved (docs/tasks.md, docs/study.md).
# Format: docs/formats/scenario.md; world frame and units as scenarios/dip_or_place.yaml.
version: 1
name: two_baths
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
  - name: bath_a                  # on the operator's left of the robot (+y)
    kind: container
    center: [0.35, 0.40]
    size: [0.14, 0.14]            # inner extent
    rim_height: 0.10
    wall_thickness: 0.01
    bottom_thickness: 0.01
    colour: [0.55, 0.62, 0.68]    # pale (saturation below the detector's 0.45)
  - name: bath_b                  # on the operator's right (-y)
    kind: container
    center: [0.30, -0.42]
    size: [0.14, 0.14]
    rim_height: 0.10
    wall_thickness: 0.01
    bottom_thickness: 0.01
    colour: [0.62, 0.60, 0.52]

object_classes:
  - name: red
    role: bath_a_and_back
    shape: cylinder
    size: [0.04, 0.06]            # diameter, height
    mass: 0.08
    colour: [0.85, 0.10, 0.10]
    friction: 0.8
    symmetry: {continuous: true}
  - name: green
    role: bath_b_and_back
    shape: cylinder
    size: [0.04, 0.06]
    mass: 0.08
    colour: [0.10, 0.75, 0.15]
    friction: 0.8
    symmetry: {continuous: true}

roles:
  - {name: bath_a_and_back, kind: dip_and_return, fixture: bath_a, depth: 0.03}
  - {name: bath_b_and_back, kind: dip_and_return, fixture: bath_b, depth: 0.03}

arrivals:
  area: rectangle
  mode: list
  # Two reds first: the red case is taught on the first, and the RUN that brings the participant
  # to the green case executes the red path on the second (its save included), so the pose
  # variable holds a value while the green case is taught. A save forgotten on the green path then
  # still moves the robot (to the red pickup) and only the restore-before-save warning tells;
  # a RUN starts with no variable set, so with red, green, ... it would show as "no value yet".
  sequence: [red, red, green, green, red, green]
  position_range: [0.02, 0.02]
  yaw_range: [-0.3, 0.3]
  first_delay: 0.5
  delay: 1.0

attendant:
  remove_returned_dip: true       # a returned cylinder is taken away once it rests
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
