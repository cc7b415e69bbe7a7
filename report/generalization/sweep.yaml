# screwlfd evaluate experiments/generalization.yaml -o report/generalization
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
  peg: 0.6
  battery: 0.8
  lock: 0.6
  screw: 0.6
trials_per_cell: 5
first_seed: 8
teacher_seeds:
- 25
- 26
- 27
- 28
- 29
duration_s: 0.0
workers: 0
