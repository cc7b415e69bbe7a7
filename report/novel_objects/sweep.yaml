# screwlfd evaluate experiments/novel_objects.yaml -o report/novel_objects
kind: trials
methods:
- ours
tasks:
- novel_peg
- novel_battery
- novel_lock
- novel_screw
- novel_screw_pitch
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
trials_per_cell: 5
first_seed: 1
teacher_seeds:
- 0
duration_s: 0.0
workers: 0
