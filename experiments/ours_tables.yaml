# Our method's cells of the paper's Tables I and II: 4 tasks x forward/reverse
# x complete/unfinished x 5 seeded trials = 80 trials (43 min on 2 cores with
# two workers). Run with:
#   screwlfd evaluate experiments/ours_tables.yaml -o report/
kind: trials
methods: [ours]
tasks: [peg, battery, lock, screw]
directions: [forward, reverse]
demonstrations: [complete, unfinished]
trials_per_cell: 5
first_seed: 1
teacher_seeds: [0]       # teacher demonstrations (bundled 0-4; others recorded and cached)
workers: 2
