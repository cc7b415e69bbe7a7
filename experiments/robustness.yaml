# Robustness (issue 15): ours on every task, forward and reverse, learned
# from unfinished demonstrations (the paper tables' fractions), 5 seeded
# trials per cell, under four conditions: 160 simulated trials. Run with:
#   screwlfd evaluate experiments/robustness.yaml -o report/robustness
# (resumable; `screwlfd evaluate --report-only report/robustness` rebuilds
# robustness.md / robustness.png from the rows done so far).
kind: trials
methods: [ours]
tasks: [peg, battery, lock, screw]
directions: [forward, reverse]
demonstrations: [unfinished]
unfinished_fraction: {peg: 0.6, lock: 0.6, battery: 0.8, screw: 0.6}
trials_per_cell: 5
first_seed: 1
teacher_seeds: [0]
duration_s: 0      # each task's experiments/TASK_DIRECTION.yaml
workers: 0
conditions:
  - name: nominal
  # A real wrist sensor's noise, and an offset of |f| 1.5 N, |tau| 0.05 N m that
  # the trial's tare (ft_sensor.tare_window_s, on by default) removes.
  - name: ft_noise_bias
    station:
      ft_sensor: {force_noise_std: 0.3, torque_noise_std: 0.01, bias: [0.04, -0.03, 0.0, 1.2, -0.9, 0.0]}
  - name: fixture_error_x2
    fixture_error_scale: 2
  - name: both
    fixture_error_scale: 2
    station:
      ft_sensor: {force_noise_std: 0.3, torque_noise_std: 0.01, bias: [0.04, -0.03, 0.0, 1.2, -0.9, 0.0]}
