# screwlfd evaluate experiments/adaptation_novel_pitch.yaml -o report/adaptation_novel_pitch
kind: trials
methods:
- ours
tasks:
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
conditions:
- name: adaptation_off
  station: {}
  fixture_error_scale: 1.0
  controller:
    adaptation:
      enabled: false
  learning: {}
- name: adaptation_on
  station: {}
  fixture_error_scale: 1.0
  controller:
    adaptation:
      enabled: true
  learning: {}
