# lock, forward, from the UNFINISHED demonstration: the bundled teacher
# demonstration (seed 0) with its contact phase cut to 60% (the key inserted
# and turned part-way), run against a fixture with the AprilTag-like pose
# error of randomization_seed 1. The skill should turn past the demonstrated
# end. Run with:
#   screwlfd run experiments/lock_forward_unfinished.yaml --plot trial.png
task: lock
direction: forward
method: ours
demonstration:
  teacher_seed: 0
  unfinished: 0.6
randomization_seed: 1
simulation:
  # Room for the whole spiral search (15 mm at 0.125 mm/s: 120 s) and the skill.
  duration_s: 150
