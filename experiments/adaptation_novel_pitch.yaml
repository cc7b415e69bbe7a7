# Online screw adaptation on the different-pitch novel screw (issue 13,
# item 3): the M6 x 1.0 screw driven by the skill learned from the M8 x 1.25
# demonstration (tasks/novel.py, experiments/novel_screw_pitch_DIRECTION.yaml),
# forward and reverse, 5 fixture seeds, without and with the adaptation (on
# by default for the screws since decisions E23: `off` says so): 20 trials.
# Run with: screwlfd evaluate experiments/adaptation_novel_pitch.yaml -o report/adaptation_novel_pitch
kind: trials
methods: [ours]
tasks: [novel_screw_pitch]
directions: [forward, reverse]
demonstrations: [complete]
trials_per_cell: 5
first_seed: 1
teacher_seeds: [0]
duration_s: 0
workers: 0
conditions:
  - name: adaptation_off
    controller: {adaptation: {enabled: false}}
  - name: adaptation_on
    controller: {adaptation: {enabled: true}}
