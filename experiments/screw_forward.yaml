# screw, forward: learn from the bundled teacher demonstration (seed 0),
# complete, and run it against a fixture whose pose carries an AprilTag-like
# error (randomization_seed). Run with: screwlfd run experiments/screw_forward.yaml
task: screw
direction: forward
method: ours
demonstration:
  teacher_seed: 0
  unfinished: 1.0
randomization_seed: 1
simulation:
  duration_s: 200
# A weld every degree round the head, not the task's 15 (decisions S8).
station:
  grasp_step_deg: 1.0
