# novel_screw, reverse: the skill learned from the ORIGINAL screw task's bundled
# teacher demonstration (seed 0, complete), moved onto the novel object's
# nominal target pose (tasks/novel.py): an M10 x 1.25 screw (5 engaged turns) at (0.55, 0.10) m.
# The fixture's true pose carries an AprilTag-like error (randomization_seed).
# Run with: screwlfd run experiments/novel_screw_reverse.yaml
task: novel_screw
direction: reverse
method: ours
demonstration:
  file: ../screwlfd_drake/data/screw_0.npz
  unfinished: 1.0
randomization_seed: 1
simulation:
  # Five turns to back out, not the M8's four: 4.08 turns took 152.6 s there,
  # this one's five (seed 1) 189.9 s.
  duration_s: 250
# The hand holds the head where it closes, not snapped onto one of the
# task's grasp poses (decisions S9; S8 before it).
station:
  grasp_where_closed: true
  grasp_reach_m: 0.006
