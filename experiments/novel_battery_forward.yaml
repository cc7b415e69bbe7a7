# novel_battery, forward: the skill learned from the ORIGINAL battery task's bundled
# teacher demonstration (seed 0, complete), moved onto the novel object's
# nominal target pose (tasks/novel.py): a 14500 cell in its own bed at (0.55, -0.10) m.
# The fixture's true pose carries an AprilTag-like error (randomization_seed).
# Run with: screwlfd run experiments/novel_battery_forward.yaml
task: novel_battery
direction: forward
method: ours
demonstration:
  file: ../screwlfd_drake/data/battery_0.npz
  unfinished: 1.0
randomization_seed: 1
simulation:
  duration_s: 150    # the search may take its whole 120 s (decisions V2)
