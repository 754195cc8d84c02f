# The training tutorial (ersa train --tutorial, or the page's Tutorial button): the study's
# introduction as steps, each explained and then tried. Format: docs/training.md ("Tutorial file").
# A step passes when the session reports what `pass` names: a feedback event of the programmer
# (feedback: applied | warning | refused | run | gesture, with an optional code) or a page event.
version: 1
title: Programming the robot by guiding it
steps:
  - id: grab
    title: Take the gripper
    text: >-
      Press the left mouse button on the gripper and hold it. While you hold it, your hand pulls the
      gripper: move the mouse to guide it in the horizontal plane, hold Shift to move it up and down.
      Let go and the arm stays where it is (gravity compensation).
    pass: {event: grab}
  - id: pin_down
    title: Absolute move (pin down)
    text: >-
      Hold the gripper still for a moment, push it down a few centimetres (Shift + drag down) and back
      up, then hold it still again. The robot stores the pose where you stood still before the gesture:
      an absolute move, a new state in the diagram on the right (highlighted: the current state).
    pass: {feedback: gesture, code: pin_down}
  - id: twist_cw
    title: Save a pose (twist clockwise)
    text: >-
      While holding the gripper still, turn the last joint clockwise and back (mouse wheel down and up,
      or E then Q). This saves the current pose in the active variable.
    pass: {feedback: applied, code: save}
  - id: variable
    title: Choose the variable (VARIABLE button, key 4)
    text: Press VARIABLE to cycle the active pose variable.
    pass: {feedback: applied, code: variable}
  - id: undo
    title: Undo (key 5)
    text: Press UNDO to remove the last command's transition. The current state goes back.
    pass: {feedback: applied, code: undo}
  - id: pin_up
    title: Relative move (pin up)
    text: From a standstill move the gripper up a few centimetres and back down, then hold still.
    pass: {feedback: applied, code: relative_move}
  - id: circle
    title: Link back (circle)
    text: >-
      Guide the gripper back over the place of an earlier state and draw a small circle (5 to 10 cm)
      in the horizontal plane, from standstill to standstill. The program links to that state.
    pass: {feedback: applied, code: link}
  - id: run
    title: Run the program (RUN, key 6)
    text: Press RUN. The robot executes your program from the start and stops where no transition fits.
    pass: {feedback: run}
