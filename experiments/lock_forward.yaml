# lock, forward: learn from the bundled teacher demonstration (seed 0),
# complete, and run it against a fixture whose pose carries an AprilTag-like
# error (randomization_seed). Run with: screwlfd run experiments/lock_forward.yaml
task: lock
direction: forward
method: ours
demonstration:
  teacher_seed: 0
  unfinished: 1.0
randomization_seed: 1
simulation:
  # Room for the whole spiral search (15 mm at 0.125 mm/s: 120 s) and the skill.
  duration_s: 150
