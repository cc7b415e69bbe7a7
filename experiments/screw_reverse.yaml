# screw, reverse: learn from the bundled teacher demonstration (seed 0),
# complete, and run it against a fixture whose pose carries an AprilTag-like
# error (randomization_seed). Run with: screwlfd run experiments/screw_reverse.yaml
task: screw
direction: reverse
method: ours
demonstration:
  teacher_seed: 0
  unfinished: 1.0
randomization_seed: 1
simulation:
  duration_s: 200
# The hand holds the head where it closes, not snapped onto one of the
# task's grasp poses (decisions S9; S8 before it).
station:
  grasp_where_closed: true
  grasp_reach_m: 0.006
