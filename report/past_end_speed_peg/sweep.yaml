# screwlfd evaluate experiments/past_end_speed_peg.yaml -o report/past_end_speed_peg
kind: trials
methods:
- ours
tasks:
- peg
directions:
- forward
demonstrations:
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
- 28
duration_s: 0.0
workers: 2
conditions:
- name: nominal
  station: {}
  fixture_error_scale: 1.0
  controller: {}
  learning: {}
- name: past_end_5mm_s
  station: {}
  fixture_error_scale: 1.0
  controller:
    progress:
      past_end_speed_m_s: 0.005
  learning: {}
