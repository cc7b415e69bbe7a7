# novel_lock, forward: the skill learned from the ORIGINAL lock task's bundled
# teacher demonstration (seed 0, complete), moved onto the novel object's
# nominal target pose (tasks/novel.py): a 32 mm key in a lock opening at 120 deg, at (0.45, -0.12) m.
# The fixture's true pose carries an AprilTag-like error (randomization_seed).
# Run with: screwlfd run experiments/novel_lock_forward.yaml
task: novel_lock
direction: forward
method: ours
demonstration:
  file: ../screwlfd_drake/data/lock_0.npz
  unfinished: 1.0
randomization_seed: 1
simulation:
  # Room for the whole spiral search (15 mm at 0.125 mm/s: 120 s) and the skill.
  duration_s: 150
