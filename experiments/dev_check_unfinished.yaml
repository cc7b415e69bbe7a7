# A quick check on development demonstrations cut short (bundled teacher seeds
# 1 and 3, fixture seeds 1-2), at the held-out sweep's cuts, after a change to
# how a cut demonstration is learned or executed, before experiments/heldout.yaml
# is run again. 24 trials.
#   screwlfd evaluate experiments/dev_check_unfinished.yaml -o report/dev_check_unfinished
kind: trials
methods: [ours]
tasks: [peg, battery, lock]
directions: [forward, reverse]
demonstrations: [unfinished]
unfinished_fraction: {peg: 0.75, battery: 0.75, lock: 0.5}
trials_per_cell: 2
first_seed: 1
teacher_seeds: [1, 3]
duration_s: 0
workers: 0
