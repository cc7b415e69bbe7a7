# screwlfd evaluate experiments/unseen_cuts_late.yaml -o report/unseen_cuts_late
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
  peg: 0.9
  battery: 0.9
  lock: 0.8
  screw: 0.85
trials_per_cell: 1
first_seed: 13
teacher_seeds:
- 0
- 25
duration_s: 0.0
workers: 2
