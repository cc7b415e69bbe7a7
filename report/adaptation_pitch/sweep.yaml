# screwlfd evaluate experiments/adaptation_pitch.yaml -o report/adaptation_pitch
kind: trials
methods:
- ours
tasks:
- screw
directions:
- forward
- reverse
demonstrations:
- unfinished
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
- name: pitch+3%_off
  station: {}
  fixture_error_scale: 1.0
  controller:
    adaptation:
      enabled: false
  learning:
    injection:
      pitch_error_fraction: 0.03
- name: pitch+3%_on
  station: {}
  fixture_error_scale: 1.0
  controller:
    adaptation:
      enabled: true
  learning:
    injection:
      pitch_error_fraction: 0.03
- name: pitch+6%_off
  station: {}
  fixture_error_scale: 1.0
  controller:
    adaptation:
      enabled: false
  learning:
    injection:
      pitch_error_fraction: 0.06
- name: pitch+6%_on
  station: {}
  fixture_error_scale: 1.0
  controller:
    adaptation:
      enabled: true
  learning:
    injection:
      pitch_error_fraction: 0.06
- name: pitch+10%_off
  station: {}
  fixture_error_scale: 1.0
  controller:
    adaptation:
      enabled: false
  learning:
    injection:
      pitch_error_fraction: 0.1
- name: pitch+10%_on
  station: {}
  fixture_error_scale: 1.0
  controller:
    adaptation:
      enabled: true
  learning:
    injection:
      pitch_error_fraction: 0.1
