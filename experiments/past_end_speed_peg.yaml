# E28's measurement (decisions.md): ours forward from the held-out teachers'
# 0.6 / 0.8 cuts at report/generalization's fixture seeds, nominal and with the opt-in
# controller.progress.past_end_speed_m_s at 5 mm/s.
#   screwlfd evaluate experiments/past_end_speed_peg.yaml -o report/past_end_speed_peg
kind: trials
methods: [ours]
tasks: [peg]
directions: [forward]
demonstrations: [unfinished]
unfinished_fraction: {peg: 0.6, lock: 0.6, battery: 0.8, screw: 0.6}
trials_per_cell: 5
first_seed: 8
teacher_seeds: [25, 28]
duration_s: 0
workers: 0
conditions:
  - {name: nominal}
  - name: past_end_5mm_s
    controller: {progress: {past_end_speed_m_s: 0.005}}
