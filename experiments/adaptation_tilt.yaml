# Online adaptation against a tilted learned direction (issue 13, item 3):
# lock and peg from their complete demonstrations, every primitive's
# direction turned by 2 or 4 deg (learning.injection.tilt_deg,
# learning/injection.py), forward and reverse, 5 fixture seeds, without and
# with the adaptation: 4 conditions x 2 tasks x 2 directions x 5 = 80 trials.
# Run with: screwlfd evaluate experiments/adaptation_tilt.yaml -o report/adaptation_tilt
kind: trials
methods: [ours]
tasks: [peg, lock]
directions: [forward, reverse]
demonstrations: [complete]
trials_per_cell: 5
first_seed: 1
teacher_seeds: [0]
duration_s: 0
workers: 0
conditions:
  - {name: tilt2_off, learning: {injection: {tilt_deg: 2.0}}}
  - name: tilt2_on
    learning: {injection: {tilt_deg: 2.0}}
    controller: {adaptation: {enabled: true}}
  - {name: tilt4_off, learning: {injection: {tilt_deg: 4.0}}}
  - name: tilt4_on
    learning: {injection: {tilt_deg: 4.0}}
    controller: {adaptation: {enabled: true}}
