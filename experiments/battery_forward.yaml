# battery, forward: learn from the bundled teacher demonstration (seed 0),
# complete, and run it against a fixture whose pose carries an AprilTag-like
# error (randomization_seed). Run with: screwlfd run experiments/battery_forward.yaml
task: battery
direction: forward
method: ours
demonstration:
  teacher_seed: 0
  unfinished: 1.0
randomization_seed: 1
simulation:
  duration_s: 150    # the search may take its whole 120 s (decisions V2)
