# screwlfd evaluate experiments/dev_check_unfinished.yaml -o report/dev_check_unfinished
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
- unfinished
unfinished_fraction:
  peg: 0.75
  battery: 0.75
  lock: 0.5
  screw: 0.6
trials_per_cell: 2
first_seed: 1
teacher_seeds:
- 1
- 3
duration_s: 0.0
workers: 0
