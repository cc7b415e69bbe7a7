# novel_lock, reverse: the skill learned from the ORIGINAL lock task's bundled
# teacher demonstration (seed 0, complete), moved onto the novel object's
# nominal target pose (tasks/novel.py): a 32 mm key in a lock opening at 120 deg, at (0.45, -0.12) m.
# The fixture's true pose carries an AprilTag-like error (randomization_seed).
# Run with: screwlfd run experiments/novel_lock_reverse.yaml
task: novel_lock
direction: reverse
method: ours
demonstration:
  file: ../screwlfd_drake/data/lock_0.npz
  unfinished: 1.0
randomization_seed: 1
simulation:
  duration_s: 60
