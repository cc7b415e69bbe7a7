# Generalization beyond the tuned demonstration (issue 12, item 5): ours only,
# 5 teacher demonstrations x 5 fixture errors per cell, forward and reverse,
# complete and cut at the paper tables' fractions, every task. Seeds never
# used while developing or in the held-out sweep: teachers 25-29 (development
# 0-19, held-out 20-24), fixture seeds 8-12 (tables 1-5, held-out 6-7).
# 4 tasks x 2 directions x 2 demonstrations x 25 = 400 trials and 20 teacher
# recordings (cached on first use). About 6 h of one core, from the rows'
# wall times (2 workers): the peg's, battery's and lock's 300 took 2.9 h of
# a core at 40a0c95 (88 min on the 2), the screws' 100 2.8 h at 9b266d2 on
# a faster machine (calibration 0.145 s; 86 min on the 2; median 51 s a
# trial forward, 129 s in reverse).
# Resumable: rerun the command.
# A cluster: --backend ray.
#   screwlfd evaluate experiments/generalization.yaml -o report/generalization
kind: trials
methods: [ours]
tasks: [peg, battery, lock, screw]
directions: [forward, reverse]
demonstrations: [complete, unfinished]
unfinished_fraction: {peg: 0.6, lock: 0.6, battery: 0.8, screw: 0.6}
trials_per_cell: 5
first_seed: 8
teacher_seeds: [25, 26, 27, 28, 29]
duration_s: 0
workers: 0
