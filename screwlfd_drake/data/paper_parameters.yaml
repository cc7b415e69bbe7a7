# The paper's published implementation parameters, as data.
#
# Paper: Hu, Zheng, Heidersberger, Lee, "Learning Forward & Reverse Skills
# from a Single Unfinished Demonstration for Constrained Manipulation Tasks".
# The paper states that segmentation parameters are fixed across all tasks
# and that only the wrench safety limits and the scalar-load weights depend
# on the task; the full values were published with it (its implementation
# details). Every number below is one of those published values (or, under
# `tasks:` and `evaluation:`, a number from the paper's experiment section);
# none is ours.
#
# What this file is for: the package's defaults must equal these numbers
# (tests/test_paper_parameters.py checks it). Where the code deliberately
# uses another value, docs/decisions.md names the deviation and the
# measurement behind it; the number here stays the paper's.
#
# Units are SI (m, s, N, N m, rad) unless the key's suffix names another
# (_deg, _samples, _hz). Vectors of six are ordered x, y, z (translation),
# then rx, ry, rz (rotation), in the end-effector frame.
format: screwlfd-paper-parameters
version: 1

control:
  # One control tick for the 6D admittance, the progress admittance and the
  # spiral search (1 kHz). Demonstrations are resampled to the same rate.
  timestep_s: 0.001

contact_detection:
  # Contact onset: the first sample whose force norm reaches this.
  force_threshold_N: 2.5

segmentation:
  # Block length B of the block-wise dominant-direction estimate (0.3 s at 1 kHz).
  block_length_samples: 300
  # Cosine thresholds tau_omega (rotation) and tau_v (translation) of the
  # boundary test and of the global merge.
  cos_threshold_rotation: 0.9
  cos_threshold_translation: 0.9
  # Weights w_omega and w_v of the in-block refinement cost.
  refinement_weight_rotation: 1.0
  refinement_weight_translation: 1.0
  # A block whose net motion is below both of these is directionless.
  small_motion_block:
    translation_m: 0.0002
    rotation_deg: 0.2
  # Hysteresis [minimum, maximum] deciding whether a part (translation or
  # rotation) of a segment counts in the global geometric refinement.
  global_refinement_hysteresis:
    translation_m: [0.002, 0.005]
    rotation_deg: [5.0, 10.0]
  # Dwell cleanup: a segment whose accumulated motion is below both is
  # merged into a neighbour.
  dwell_cleanup:
    translation_m: 0.005
    rotation_deg: 10.0

screw_fitting:
  # w_R and w_T of the weighted se(3) residual, and the robust loss rho.
  weight_rotation: 1.0
  weight_translation: 1.0
  loss: huber

spiral_search:
  rate_hz: 2.0                       # spiral points per second
  max_radius_m: 0.015                # the search gives up beyond this radius
  angular_rate_rad_s: 0.5
  radial_rate_m_s: 0.000125          # 0.125 mm/s
  termination_force_N: 4.0           # axial push below this: the object dropped in ...
  termination_stable_samples: 5      # ... on this many consecutive spiral samples

admittance_6d:
  # M dx'' + B dx' + K dx = w, diagonal, in the end-effector frame.
  M_diag: [0.2, 0.2, 0.2, 0.05, 0.05, 0.05]
  B_diag: [40.0, 40.0, 40.0, 3.0, 3.0, 3.0]
  K_diag: [1000.0, 1000.0, 1000.0, 4.0, 4.0, 4.0]
  # The correction is clamped per axis to these magnitudes.
  correction_limit_translation_m: 0.004
  correction_limit_rotation_rad: 0.1

progress_admittance_1d:
  # M_theta v' + B_theta v = -L with B_theta = damping_speed_product / |nominal
  # progress speed| and M_theta = mass_to_damping * B_theta.
  damping_speed_product: 10.0
  mass_to_damping: 0.05
  # A primitive is complete when its progress speed stays below this fraction
  # of the nominal speed for this long.
  termination_speed_fraction: 0.10
  termination_duration_s: 0.3

# Per task (the lock per phase): the weights of the scalar load
# L = kF_par F_par + kT_par tau_par + kF_perp F_perp + kT_perp tau_perp and the
# wrench safety limits (|F|; torque perpendicular to the tool axis; |tz| about it).
task_wrench:
  peg:
    load_weights: {kF_par: 1.0, kT_par: 5.0, kF_perp: 0.1, kT_perp: 0.1}
    limits: {force_limit_N: 25.0, torque_limit_Nm: 2.0, tz_limit_Nm: 10.0}
  battery:
    load_weights: {kF_par: 1.5, kT_par: 10.0, kF_perp: 1.0, kT_perp: 1.0}
    limits: {force_limit_N: 25.0, torque_limit_Nm: 3.0, tz_limit_Nm: 10.0}
  lock_insertion:
    load_weights: {kF_par: 0.5, kT_par: 1.0, kF_perp: 0.1, kT_perp: 0.1}
    limits: {force_limit_N: 25.0, torque_limit_Nm: 2.0, tz_limit_Nm: 0.6}
  lock_rotation:
    load_weights: {kF_par: 1.0, kT_par: 30.0, kF_perp: 0.1, kT_perp: 0.1}
    limits: {force_limit_N: 25.0, torque_limit_Nm: 2.0, tz_limit_Nm: 0.6}
  screw:
    load_weights: {kF_par: 1.0, kT_par: 30.0, kF_perp: 0.1, kT_perp: 0.1}
    limits: {force_limit_N: 25.0, torque_limit_Nm: 3.0, tz_limit_Nm: 10.0}

# The experiment section's task descriptions.
tasks:
  peg:
    clearance_m: 0.001               # "approximately 1 mm"
    success_depth_m: 0.023           # forward: insertion deeper than 2.3 cm ...
    max_depth_m: 0.025               # ... of at most 2.5 cm
  battery:
    # Three contact phases: slide along the spring channel, tilt onto the
    # bottom surface, seating translation.
    contact_phases: 3
    success_left_surface_inside: 0.75  # forward: at least 75% of the left surface in the bed
  lock:
    clearance_below_m: 0.0005        # "less than 0.5 mm"; success: the lock fully opened
  screw:
    clearance_m: 0.001               # "approximately 1 mm"
    threads_remaining_demo: 2.0      # the demonstration starts with two threads left
    threads_remaining_eval: [1.0, 3.0]  # trials start with 1 to 3 threads left
    regrasp_rotation_deg: 90.0       # open, rotate back and regrasp after about 90 deg

evaluation:
  trials_per_cell: 5                 # 4 tasks x 2 directions x 2 demonstrations x 5 = 80 per method
  segmentation_demos_per_task: 5     # 20 demonstrations in all
  boundary_f1_tolerances_s: [0.2, 0.5, 0.8]
