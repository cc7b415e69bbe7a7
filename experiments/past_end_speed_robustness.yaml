# E28's measurement (decisions.md): report/robustness's forward peg, battery and lock rows
# again with the opt-in controller.progress.past_end_speed_m_s at 5 mm/s under each of
# its conditions (compare by cell, condition and seed).
#   screwlfd evaluate experiments/past_end_speed_robustness.yaml -o report/past_end_speed_robustness
kind: trials
methods: [ours]
tasks: [peg, battery, lock]
directions: [forward]
demonstrations: [unfinished]
unfinished_fraction: {peg: 0.6, lock: 0.6, battery: 0.8, screw: 0.6}
trials_per_cell: 5
first_seed: 1
teacher_seeds: [0]
duration_s: 0
workers: 0
conditions:
  - name: past_end
    controller: {progress: {past_end_speed_m_s: 0.005}}
  - name: past_end_ft_noise_bias
    controller: {progress: {past_end_speed_m_s: 0.005}}
    station:
      ft_sensor: {force_noise_std: 0.3, torque_noise_std: 0.01, bias: [0.04, -0.03, 0.0, 1.2, -0.9, 0.0]}
  - name: past_end_fixture_error_x2
    controller: {progress: {past_end_speed_m_s: 0.005}}
    fixture_error_scale: 2
  - name: past_end_both
    controller: {progress: {past_end_speed_m_s: 0.005}}
    fixture_error_scale: 2
    station:
      ft_sensor: {force_noise_std: 0.3, torque_noise_std: 0.01, bias: [0.04, -0.03, 0.0, 1.2, -0.9, 0.0]}
