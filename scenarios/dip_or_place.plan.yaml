# Teaching plan for scenarios/dip_or_place.yaml (format: docs/formats/plan.md): what a competent
# participant intends, case by case as objects arrive. It builds the structure of the reference
# program scenarios/programs/dip_or_place.json (same states and transitions in the same order).
# Places follow the scenario's layout, so this plan teaches any reachable layout:
# {object: [dx, dy, dz]} offset from the centre of the object in the arrival rectangle when the
# case started; {fixture: NAME, ...} relative to the scenario's fixture NAME: {fixture: crosses,
# mark: i, z: h} above cross i (0 = the rightmost), {fixture: container, offset: [dx, dy, dz]} from
# the centre of the container's rim opening, {fixture: rectangle, offset: [dx, dy, dz]} in the
# arrival rectangle's own frame from its centre on the table top; {table: [...]} from the table
# top's centre; {world: [x, y, z]} a fixed TCP position (avoid: it does not follow the layout).
# The observation pose is above the rectangle's centre at the wrist camera's working height
# (0.50 m: the whole rectangle in view, the crosses outside the acceptance cone).
# The gripper always points down; `align: object` turns it to the object's yaw.
version: 1
scenario: dip_or_place
home: {fixture: rectangle, offset: [-0.10, -0.05, 0.60]}   # the robot starts here, not at the observation pose (link tie rule)
setup:
  # The researcher puts a cube on the rightmost cross before the session, so the "cross occupied"
  # case can be taught with the first cube (as in the study's instructions).
  occupied_crosses: [0]
  # A participant who demonstrates loops twice (profile loops: demonstrate_twice) needs the second
  # iteration to see what the first saw: a cube on cross 1 too, put there just before and taken
  # away once the case is taught.
  demonstration_crosses: [1]
link_circle_height: 0.01          # circles are drawn 1 cm above the target state's place
max_session_time_s: 1500

cases:
  - name: dip
    teach_when: {state: start, sees: dip}
    steps:
      - {do: absolute_move, label: observe, at: {fixture: rectangle, offset: [0, 0, 0.50]}}
      - {do: branch, label: dip_object, expect: new_input}
      - {do: object_move, label: dip_above, at: {object: [0, 0, 0.105]}, align: object}
      - {do: relative_move, label: dip_at, at: {object: [0, 0, 0.005]}}
      - {do: gripper, label: dip_closed}
      - {do: save, label: dip_saved}
      - {do: relative_move, label: dip_lifted, at: {object: [0, 0, 0.155]}}
      - {do: absolute_move, label: dip_over_container, at: {fixture: container, offset: [0, 0, 0.15]}}
      - {do: absolute_move, label: dip_in_container, at: {fixture: container, offset: [0, 0, -0.005]}}
      - {do: absolute_move, label: dip_out, at: {fixture: container, offset: [0, 0, 0.15]}}
      - {do: absolute_move, label: dip_via, at: {fixture: rectangle, offset: [0, 0, 0.20]}}
      - {do: restore, label: dip_restored}
      - {do: gripper, label: dip_released}
      - {do: relative_move, label: dip_clear, at: {object: [0, 0, 0.155]}}
      - {do: absolute_move, label: dip_home, at: {fixture: rectangle, offset: [0, 0, 0.50]}}
      - {do: link, to: observe}

  - name: place
    teach_when: {state: observe, sees: place}   # a run gets stuck at observe with a cube
    steps:
      - {do: branch, label: place_object, expect: new_input}
      - {do: object_move, label: place_above, at: {object: [0, 0, 0.105]}, align: object}
      - {do: relative_move, label: place_at, at: {object: [0, 0, 0.005]}}
      - {do: gripper, label: place_closed}
      - {do: relative_move, label: place_lifted, at: {object: [0, 0, 0.155]}}
      - {do: absolute_move, label: cross_check, at: {fixture: crosses, mark: 0, z: 0.24}}
      - {do: branch, label: cross_occupied, expect: new_input}
      - {do: relative_move, label: cross_next, at: {fixture: crosses, mark: 1, z: 0.24}}
      - do: link
        to: cross_check
        # Or, with loops: demonstrate_twice, the body once more (cross 1 is occupied as well),
        # then LOOP: the programmer rolls the two iterations into this same loop, and the rest of
        # the case is taught where the second iteration ended (its cross places one cross on).
        demonstrate:
          - {do: branch, at: {fixture: crosses, mark: 1, z: 0.24}, expect: new_input}
          - {do: relative_move, at: {fixture: crosses, mark: 2, z: 0.24}}
      # Back over the free cross, where the program will be when it checks again: teach "free".
      - {do: guide, at: {fixture: crosses, mark: 1, z: 0.24}}
      - {do: branch, expect: s0}
      - {do: relative_move, label: cross_at, at: {fixture: crosses, mark: 1, z: 0.027}}
      - {do: gripper, label: cross_released}
      - {do: relative_move, label: cross_clear, at: {fixture: crosses, mark: 1, z: 0.177}}
      - {do: absolute_move, label: place_home, at: {fixture: rectangle, offset: [0, 0, 0.50]}}
      - {do: link, to: observe}
