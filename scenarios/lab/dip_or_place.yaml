# A study protocol for `ersa lab` (docs/lab.md, format docs/formats/lab-protocol.md): the paper's
# dip-or-place task taught by guiding the simulated arm in the browser. The texts are examples: a
# lab writes its own consent text (its ethics board's) and introduction. Paths are relative to
# this file.
version: 1
title: Programming a robot by guiding it
scenario: ../dip_or_place.yaml
consent:
  title: Consent
  text: |
    This study is about how people program a robot by guiding its arm. You will teach a simulated
    robot a small task in this browser page, then answer a few questions about it. It takes about
    30 minutes.

    What you do on the page (the arm's motion, the buttons you press, your answers) is recorded
    under a participant number, not your name. You may stop at any time without giving a reason;
    the researcher will then delete your data if you ask.

    Do you agree to take part?
  agree: I agree to take part
  decline: I do not agree
introduction:
  title: The task
  text: |
    Objects arrive one at a time in the rectangle in front of the robot. A round object is dipped
    into the container and put back where it was; a cube is placed on the first free cross,
    counted from the right.

    You teach the robot by guiding the gripper with the mouse and making small gestures with it
    (pin down, pin up, twist, circle) and by pressing the gripper's buttons. First a short tutorial
    shows each of them, then you can practise, then you teach the task.

    If you are stuck, press "Ask for a hint": the researcher will answer.
tutorial:
  title: Tutorial
  text: Follow the tutorial's steps on the right. Press Continue when you have done them (or when you want to go on).
practice:
  title: Practice
  text: Try the gestures and buttons freely; nothing here is scored. Press Continue to start the task.
  time_limit_s: 600
task:
  title: The task
  text: Teach the robot both cases (round object and cube). Press "I am done" when the program does the task.
  time_limit_s: 1800
questionnaires:
  - ../questionnaires/sus.yaml
  - ../questionnaires/nasa_tlx.yaml
thanks:
  title: Thank you
  text: |
    That was all. Thank you for taking part! Please tell the researcher that you are done.
