# screwlfd evaluate experiments/dev_check.yaml -o report/dev_check
kind: trials
methods:
- ours
tasks:
- peg
- battery
- lock
directions:
- forward
- reverse
demonstrations:
- complete
unfinished_fraction:
  peg: 0.6
  battery: 0.8
  lock: 0.6
  screw: 0.6
trials_per_cell: 2
first_seed: 1
teacher_seeds:
- 1
- 3
duration_s: 0.0
workers: 0
