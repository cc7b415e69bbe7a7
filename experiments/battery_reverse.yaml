# battery, reverse: learn from the bundled teacher demonstration (seed 0),
# complete, and run it against a fixture whose pose carries an AprilTag-like
# error (randomization_seed). Run with: screwlfd run experiments/battery_reverse.yaml
task: battery
direction: reverse
method: ours
demonstration:
  teacher_seed: 0
  unfinished: 1.0
randomization_seed: 1
simulation:
  duration_s: 60
controller:
  # Release probing (our parameters, the paper gives none): the wrist sensor
  # also reads the hand's own inertia, ~0.8 kg, so the default 4 Hz, 1.5 mm
  # dither (0.95 m/s^2) reads 0.7 N in free air, a load of 0.7 with the
  # battery's perpendicular weight kF_perp = 1 (the peg's 0.1 gives 0.07),
  # against the 0.1 threshold: never released. One turn a second (0.06 m/s^2,
  # 0.05 N) keeps the probe's own reading below the threshold.
  probing:
    period_s: 1.5
    window_s: 1.0
    frequency_hz: 1.0
