# E28's measurement (decisions.md): report/heldout's forward peg, battery and lock rows
# again with the opt-in controller.progress.past_end_speed_m_s at 5 mm/s (compare by cell and seed).
#   screwlfd evaluate experiments/past_end_speed_heldout.yaml -o report/past_end_speed_heldout
kind: trials
methods: [ours]
tasks: [peg, battery, lock]
directions: [forward]
demonstrations: [complete, unfinished]
unfinished_fraction: {peg: 0.75, battery: 0.75, lock: 0.5, screw: 0.7}
trials_per_cell: 2
first_seed: 6
teacher_seeds: [20, 21, 22, 23, 24]
duration_s: 0
workers: 0
conditions:
  - name: past_end_5mm_s
    controller: {progress: {past_end_speed_m_s: 0.005}}
