"""The simulated teachers: scripted kinesthetic demonstrations of every task.

`demonstrate.record_demonstration(task, seed)` runs the task's teacher (the
registry's `teacher_script` entry point) and returns a validated
Demonstration with ground truth (contact onset, segment boundaries) and a
report.DemoReport. Two hands, one recorder (recorder.record):
- CompliantHand (compliant_hand.py) plays a phase script (script.py: peg,
  lock, battery) and yields to what it feels;
- PoseScriptHand (pose_script_hand.py) replays a script of time (screw.py:
  the regrasps), giving way in tilt only to a bending moment past its limit.
validation.py lists what every recording is checked for.
"""
