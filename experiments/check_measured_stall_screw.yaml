# (Run at 07064bd, when the option also acted forward; since decisions E22 it is on by default and read in reverse only.)
# The screw with the optional stall on measured progress (decisions E21):
# complete and 0.6 cut, forward and reverse, bundled teacher 0, fixture seed 1
# (4 trials, ~10 min on 2 workers). Run with:
#   screwlfd evaluate experiments/check_measured_stall_screw.yaml -o report/check_measured_stall_screw
kind: trials
methods: [ours]
tasks: [screw]
directions: [forward, reverse]
demonstrations: [complete, unfinished]
unfinished_fraction: {screw: 0.6}
trials_per_cell: 1
first_seed: 1
teacher_seeds: [0]
duration_s: 0
workers: 0
conditions:
  - name: measured_stall
    controller:
      progress: {measured_window_stall: true}
