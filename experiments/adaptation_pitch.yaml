# Online screw adaptation against a stitching pitch error (issue 13, item 3):
# the unfinished screw demonstration (60%), its fitted pitch made 3, 6 or 10%
# too large (learning.injection.pitch_error_fraction, learning/injection.py),
# forward and reverse, 5 fixture seeds, without and with the adaptation
# (controller.adaptation.enabled; on by default for the screws since
# decisions E23, so `off` says so): 6 conditions x 2 directions x 5 = 60 trials.
# Run with: screwlfd evaluate experiments/adaptation_pitch.yaml -o report/adaptation_pitch
kind: trials
methods: [ours]
tasks: [screw]
directions: [forward, reverse]
demonstrations: [unfinished]
unfinished_fraction: {screw: 0.6}
trials_per_cell: 5
first_seed: 1
teacher_seeds: [0]
duration_s: 0      # experiments/screw_DIRECTION.yaml's duration
workers: 0
conditions:
  - name: pitch+3%_off
    learning: {injection: {pitch_error_fraction: 0.03}}
    controller: {adaptation: {enabled: false}}
  - name: pitch+3%_on
    learning: {injection: {pitch_error_fraction: 0.03}}
    controller: {adaptation: {enabled: true}}
  - name: pitch+6%_off
    learning: {injection: {pitch_error_fraction: 0.06}}
    controller: {adaptation: {enabled: false}}
  - name: pitch+6%_on
    learning: {injection: {pitch_error_fraction: 0.06}}
    controller: {adaptation: {enabled: true}}
  - name: pitch+10%_off
    learning: {injection: {pitch_error_fraction: 0.10}}
    controller: {adaptation: {enabled: false}}
  - name: pitch+10%_on
    learning: {injection: {pitch_error_fraction: 0.10}}
    controller: {adaptation: {enabled: true}}
