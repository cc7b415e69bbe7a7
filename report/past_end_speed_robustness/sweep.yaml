# screwlfd evaluate experiments/past_end_speed_robustness.yaml -o report/past_end_speed_robustness
kind: trials
methods:
- ours
tasks:
- peg
- battery
- lock
directions:
- forward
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
workers: 2
conditions:
- name: past_end
  station: {}
  fixture_error_scale: 1.0
  controller:
    progress:
      past_end_speed_m_s: 0.005
  learning: {}
- name: past_end_ft_noise_bias
  station:
    ft_sensor:
      force_noise_std: 0.3
      torque_noise_std: 0.01
      bias:
      - 0.04
      - -0.03
      - 0.0
      - 1.2
      - -0.9
      - 0.0
  fixture_error_scale: 1.0
  controller:
    progress:
      past_end_speed_m_s: 0.005
  learning: {}
- name: past_end_fixture_error_x2
  station: {}
  fixture_error_scale: 2.0
  controller:
    progress:
      past_end_speed_m_s: 0.005
  learning: {}
- name: past_end_both
  station:
    ft_sensor:
      force_noise_std: 0.3
      torque_noise_std: 0.01
      bias:
      - 0.04
      - -0.03
      - 0.0
      - 1.2
      - -0.9
      - 0.0
  fixture_error_scale: 2.0
  controller:
    progress:
      past_end_speed_m_s: 0.005
  learning: {}
