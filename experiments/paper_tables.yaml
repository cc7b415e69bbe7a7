# The paper's Tables I and II (success rates from complete and unfinished
# demonstrations): 4 methods x 4 tasks x forward/reverse x 5 seeded trials
# per cell, 320 simulated trials. Run with:
#   screwlfd evaluate experiments/paper_tables.yaml -o report/
# (hours on 2 cores; trim methods/tasks/trials_per_cell for a quicker look).
kind: trials
methods: [ours, dmp, dmp_admittance, dmp_twist_admittance]
tasks: [peg, battery, lock, screw]
directions: [forward, reverse]
demonstrations: [complete, unfinished]
unfinished_fraction: {peg: 0.6, lock: 0.6, battery: 0.8, screw: 0.6}
trials_per_cell: 5
first_seed: 1
teacher_seeds: [0]       # teacher demonstrations (bundled 0-4; others recorded and cached)
duration_s: 0      # each task's experiments/TASK_DIRECTION.yaml (its settings too)
workers: 0
