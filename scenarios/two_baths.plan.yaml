# Teaching plan for scenarios/two_baths.yaml (format: docs/formats/plan.md): the study's dip case
# twice, once per class and bath. Both branches use the active pose variable (d1): saved at the
# pickup, restored for the return. It builds the structure of scenarios/programs/two_baths.json.
version: 1
scenario: two_baths
home: {fixture: rectangle, offset: [-0.10, -0.05, 0.60]}   # not the observation pose (link tie rule)
link_circle_height: 0.01
max_session_time_s: 1500

cases:
  - name: red
    teach_when: {state: start, sees: red}
    steps:
      - {do: absolute_move, label: observe, at: {fixture: rectangle, offset: [0, 0, 0.50]}}
      - {do: branch, label: red_object, expect: new_input}
      - {do: object_move, label: red_above, at: {object: [0, 0, 0.105]}, align: object}
      - {do: relative_move, label: red_at, at: {object: [0, 0, 0.005]}}
      - {do: gripper, label: red_closed}
      - {do: save, label: red_saved}
      - {do: relative_move, label: red_lifted, at: {object: [0, 0, 0.155]}}
      - {do: absolute_move, label: red_over_bath, at: {fixture: bath_a, offset: [0, 0, 0.15]}}
      - {do: absolute_move, label: red_in_bath, at: {fixture: bath_a, offset: [0, 0, -0.005]}}
      - {do: absolute_move, label: red_out, at: {fixture: bath_a, offset: [0, 0, 0.15]}}
      - {do: absolute_move, label: red_via, at: {fixture: rectangle, offset: [0, 0, 0.20]}}
      - {do: restore, label: red_restored}
      - {do: gripper, label: red_released}
      - {do: relative_move, label: red_clear, at: {object: [0, 0, 0.155]}}
      - {do: absolute_move, label: red_home, at: {fixture: rectangle, offset: [0, 0, 0.50]}}
      - {do: link, to: observe}

  - name: green
    teach_when: {state: observe, sees: green}
    steps:
      - {do: branch, label: green_object, expect: new_input}
      - {do: object_move, label: green_above, at: {object: [0, 0, 0.105]}, align: object}
      - {do: relative_move, label: green_at, at: {object: [0, 0, 0.005]}}
      - {do: gripper, label: green_closed}
      - {do: save, label: green_saved}
      - {do: relative_move, label: green_lifted, at: {object: [0, 0, 0.155]}}
      - {do: absolute_move, label: green_over_bath, at: {fixture: bath_b, offset: [0, 0, 0.15]}}
      - {do: absolute_move, label: green_in_bath, at: {fixture: bath_b, offset: [0, 0, -0.005]}}
      - {do: absolute_move, label: green_out, at: {fixture: bath_b, offset: [0, 0, 0.15]}}
      - {do: absolute_move, label: green_via, at: {fixture: rectangle, offset: [0, 0, 0.20]}}
      - {do: restore, label: green_restored}
      - {do: gripper, label: green_released}
      - {do: relative_move, label: green_clear, at: {object: [0, 0, 0.155]}}
      - {do: absolute_move, label: green_home, at: {fixture: rectangle, offset: [0, 0, 0.50]}}
      - {do: link, to: observe}
