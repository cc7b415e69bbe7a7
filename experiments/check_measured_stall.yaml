# (Run at 07064bd, when the option also acted forward; since decisions E22 it is on by default and read in reverse only.)
# The development checks (dev_check.yaml and dev_check_unfinished.yaml, teachers
# 1 and 3, fixture seeds 1-2) with the optional stall on measured progress
# (controller.progress.measured_window_stall, decisions E21): 48 trials. Run with:
#   screwlfd evaluate experiments/check_measured_stall.yaml -o report/check_measured_stall
kind: trials
methods: [ours]
tasks: [peg, battery, lock]
directions: [forward, reverse]
demonstrations: [complete, unfinished]
unfinished_fraction: {peg: 0.75, battery: 0.75, lock: 0.5}
trials_per_cell: 2
first_seed: 1
teacher_seeds: [1, 3]
duration_s: 0
workers: 0
conditions:
  - name: measured_stall
    controller:
      progress: {measured_window_stall: true}
