# A quick check on development demonstrations (bundled teacher seeds 1 and 3,
# fixture seeds 1-2) after a change to learning or execution, before the
# held-out sweep (experiments/heldout.yaml) is run. 24 trials.
#   screwlfd evaluate experiments/dev_check.yaml -o report/dev_check
kind: trials
methods: [ours]
tasks: [peg, battery, lock]
directions: [forward, reverse]
demonstrations: [complete]
trials_per_cell: 2
first_seed: 1
teacher_seeds: [1, 3]
duration_s: 0
workers: 0
