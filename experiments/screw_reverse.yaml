# screw, reverse: learn from the bundled teacher demonstration (seed 0),
# complete, and run it against a fixture whose pose carries an AprilTag-like
# error (randomization_seed). Run with: screwlfd run experiments/screw_reverse.yaml
task: screw
direction: reverse
method: ours
demonstration:
  teacher_seed: 0
  unfinished: 1.0
randomization_seed: 1
simulation:
  duration_s: 200
controller:
  # Release probing (our parameters, the paper gives none), as for the
  # battery: the wrist sensor also reads the hand's own inertia, so the
  # default 4 Hz, 1.5 mm dither reads 0.5-0.9 N on a screw whose thread has
  # let go (a load of ~0.07 with kF_perp = 0.1), and with the screw's
  # kT_par = 30 the hand's wobble about the axis adds as much: measured,
  # the free screw's probe medians were 0.099-0.113 against the 0.1
  # threshold. One slow turn a second keeps the probe's own reading low.
  probing:
    period_s: 1.5
    window_s: 1.0
    frequency_hz: 1.0
