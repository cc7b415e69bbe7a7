# One trial of the adaptation experiments (issue 13): the screw skill learned
# from the unfinished (60%) demonstration with its fitted pitch made 10% too
# large (learning.injection, learning/injection.py), run in reverse with the
# online screw adaptation on (controller.adaptation). The sweeps:
# experiments/adaptation_{pitch,tilt,novel_pitch}.yaml.
# Run with: screwlfd run experiments/adaptation_screw_pitch_reverse.yaml
# (the estimate as it runs: PYTHONPATH=. python scripts/adaptation_trace.py THIS_FILE)
task: screw
direction: reverse
method: ours
demonstration:
  teacher_seed: 0
  unfinished: 0.6
randomization_seed: 1
simulation:
  duration_s: 200
learning:
  injection:
    pitch_error_fraction: 0.10
controller:
  adaptation:
    enabled: true
# The hand holds the head where it closes, not snapped onto one of the
# task's grasp poses (decisions S9; S8 before it).
station:
  grasp_where_closed: true
  grasp_reach_m: 0.006
