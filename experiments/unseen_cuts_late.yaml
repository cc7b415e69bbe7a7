# Unseen cuts (issue 13's note, scratch turned report): ours on every task from
# demonstration cuts no other sweep uses, the bundled teacher 0 and held-out
# teacher 25, at fixture seed 13 (a large error: 3.7 mm, -6.2 mm, 1.4 deg).
#   screwlfd evaluate experiments/unseen_cuts_late.yaml -o report/unseen_cuts_late
kind: trials
methods: [ours]
tasks: [peg, battery, lock, screw]
directions: [forward, reverse]
demonstrations: [unfinished]
unfinished_fraction: {peg: 0.9, lock: 0.8, battery: 0.9, screw: 0.85}
trials_per_cell: 1
first_seed: 13
teacher_seeds: [0, 25]
duration_s: 0
workers: 0
