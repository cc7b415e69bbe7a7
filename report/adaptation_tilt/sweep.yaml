# screwlfd evaluate experiments/adaptation_tilt.yaml -o report/adaptation_tilt
kind: trials
methods:
- ours
tasks:
- peg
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
trials_per_cell: 5
first_seed: 1
teacher_seeds:
- 0
duration_s: 0.0
workers: 0
conditions:
- name: tilt2_off
  station: {}
  fixture_error_scale: 1.0
  controller: {}
  learning:
    injection:
      tilt_deg: 2.0
- name: tilt2_on
  station: {}
  fixture_error_scale: 1.0
  controller:
    adaptation:
      enabled: true
  learning:
    injection:
      tilt_deg: 2.0
- name: tilt4_off
  station: {}
  fixture_error_scale: 1.0
  controller: {}
  learning:
    injection:
      tilt_deg: 4.0
- name: tilt4_on
  station: {}
  fixture_error_scale: 1.0
  controller:
    adaptation:
      enabled: true
  learning:
    injection:
      tilt_deg: 4.0
