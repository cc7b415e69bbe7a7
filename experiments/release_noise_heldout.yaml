# E27's check on held-out teachers (decisions.md): report/heldout's reverse peg, battery
# and lock cells from their cuts, under the robustness sweep's F/T noise and bias.
#   screwlfd evaluate experiments/release_noise_heldout.yaml -o report/release_noise_heldout
kind: trials
methods: [ours]
tasks: [peg, battery, lock]
directions: [reverse]
demonstrations: [unfinished]
unfinished_fraction: {peg: 0.75, battery: 0.75, lock: 0.5, screw: 0.7}
trials_per_cell: 2
first_seed: 6
teacher_seeds: [20, 21, 22, 23, 24]
duration_s: 0
workers: 0
conditions:
  - name: ft_noise_bias
    station:
      ft_sensor: {force_noise_std: 0.3, torque_noise_std: 0.01, bias: [0.04, -0.03, 0.0, 1.2, -0.9, 0.0]}
