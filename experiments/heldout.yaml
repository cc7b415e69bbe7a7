# Held-out evaluation (issue 10): our method on teacher demonstrations, fixture
# errors and cuts that were never used while developing it. Written before it
# was first run and never tuned on: teacher seeds 20-24 (development used 0-19),
# fixture seeds 6-7 (the paper tables use 1-5), cuts other than the tuned ones
# (peg 0.5/0.6, lock 0.6/0.65, battery 0.8/0.85, screw 0.5/0.6).
#   screwlfd evaluate experiments/heldout.yaml -o report/heldout
# 160 trials and 20 teacher recordings (cached): a few hours on 2 cores.
kind: trials
methods: [ours]
tasks: [peg, battery, lock, screw]
directions: [forward, reverse]
demonstrations: [complete, unfinished]
unfinished_fraction: {peg: 0.75, battery: 0.75, lock: 0.5, screw: 0.7}
trials_per_cell: 2
first_seed: 6
teacher_seeds: [20, 21, 22, 23, 24]
duration_s: 0
workers: 0
