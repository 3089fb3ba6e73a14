name: puma_wipe
description: >-
  PUMA 560 with a ball probe wiping a table (khatib (17-19), Fig. 2): it presses 10 N as in
  puma_press, then slides 0.3 m along y at up to 0.1 m/s still holding 10 N against Coulomb
  friction (μ = 0.3, 3 N), the force row closed around a wrist force/torque sensor, the
  tangential rows on the attractor's straight line; the table's height and place are drawn from
  the seed.
include: puma_press.yaml
robot:
  # The probe 2 cm above the start of the stroke, pointing straight down.
  q0: [0.0001, 0.1855, -2.5272, 0, -0.8, -3.1415]
simulation:
  duration: 9
controller:
  # Stiff enough that the 3 N of friction bend the stroke by less than 2 mm.
  gains: {kp: 900, kd: 60, ko: 900, ka: 60}
fields:
  v_max: 0.1
goals:
  - position: [0.72, -0.15, 0.31]
    orientation: [0, 1, 0, 0]
    tolerance: 0.005
    dwell: 1.5
    force: {value: [0, 0, -10], profile: ramp, time: 0.5, gain: 1, damping: 100}
  - position: [0.72, 0.15, 0.31]
    orientation: [0, 1, 0, 0]
    tolerance: 0.002
    dwell: 0.5
    force: {value: [0, 0, -10], gain: 1, damping: 100}
success:
  within: 9
  max_force_rms_error: 1.0
  min_clearance: 0.02
