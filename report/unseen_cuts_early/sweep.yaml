# screwlfd evaluate experiments/unseen_cuts_early.yaml -o report/unseen_cuts_early
kind: trials
methods:
- ours
tasks:
- peg
- battery
- lock
- screw
directions:
- forward
- reverse
demonstrations:
- unfinished
unfinished_fraction:
  peg: 0.45
  battery: 0.65
  lock: 0.4
  screw: 0.5
trials_per_cell: 1
first_seed: 13
teacher_seeds:
- 0
- 25
duration_s: 0.0
workers: 2
