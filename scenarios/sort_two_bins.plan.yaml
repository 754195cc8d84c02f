# Teaching plan for scenarios/sort_two_bins.yaml (format: docs/formats/plan.md): observe the
# rectangle, branch on the class, pick relative to the object, carry it over its bin, let go, and
# back to observe. It builds the structure of scenarios/programs/sort_two_bins.json.
version: 1
scenario: sort_two_bins
home: {fixture: rectangle, offset: [-0.10, -0.05, 0.60]}   # not the observation pose (link tie rule)
link_circle_height: 0.01
max_session_time_s: 1200

cases:
  - name: red
    teach_when: {state: start, sees: red}
    steps:
      - {do: absolute_move, label: observe, at: {fixture: rectangle, offset: [0, 0, 0.50]}}
      - {do: branch, label: red_object, expect: new_input}
      - {do: object_move, label: red_above, at: {object: [0, 0, 0.105]}, align: object}
      - {do: relative_move, label: red_at, at: {object: [0, 0, 0.005]}}
      - {do: gripper, label: red_closed}
      - {do: relative_move, label: red_lifted, at: {object: [0, 0, 0.155]}}
      - {do: absolute_move, label: red_over_bin, at: {fixture: red_bin, offset: [0, 0, 0.10]}}
      - {do: absolute_move, label: red_in_bin, at: {fixture: red_bin, offset: [0, 0, 0.03]}}
      - {do: gripper, label: red_released}
      - {do: absolute_move, label: red_home, at: {fixture: rectangle, offset: [0, 0, 0.50]}}
      - {do: link, to: observe}

  - name: blue
    teach_when: {state: observe, sees: blue}   # a run gets stuck at observe with a blue cube
    steps:
      - {do: branch, label: blue_object, expect: new_input}
      - {do: object_move, label: blue_above, at: {object: [0, 0, 0.105]}, align: object}
      - {do: relative_move, label: blue_at, at: {object: [0, 0, 0.005]}}
      - {do: gripper, label: blue_closed}
      - {do: relative_move, label: blue_lifted, at: {object: [0, 0, 0.155]}}
      - {do: absolute_move, label: blue_over_bin, at: {fixture: blue_bin, offset: [0, 0, 0.10]}}
      - {do: absolute_move, label: blue_in_bin, at: {fixture: blue_bin, offset: [0, 0, 0.03]}}
      - {do: gripper, label: blue_released}
      - {do: absolute_move, label: blue_home, at: {fixture: rectangle, offset: [0, 0, 0.50]}}
      - {do: link, to: observe}
