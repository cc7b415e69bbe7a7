# novel_peg, forward: the skill learned from the ORIGINAL peg task's bundled
# teacher demonstration (seed 0, complete), moved onto the novel object's
# nominal target pose (tasks/novel.py): a 16 x 24 mm rectangular peg in a 30 mm deep hole at (0.45, 0.12) m, turned 20 deg.
# The fixture's true pose carries an AprilTag-like error (randomization_seed).
# Run with: screwlfd run experiments/novel_peg_forward.yaml
task: novel_peg
direction: forward
method: ours
demonstration:
  file: ../screwlfd_drake/data/peg_0.npz
  unfinished: 1.0
randomization_seed: 1
simulation:
  # Room for the whole spiral search (15 mm at 0.125 mm/s: 120 s) and the skill.
  duration_s: 150
