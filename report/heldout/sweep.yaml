# screwlfd evaluate experiments/heldout.yaml -o report/heldout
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
- complete
- unfinished
unfinished_fraction:
  peg: 0.75
  battery: 0.75
  lock: 0.5
  screw: 0.7
trials_per_cell: 2
first_seed: 6
teacher_seeds:
- 20
- 21
- 22
- 23
- 24
duration_s: 0.0
workers: 0
