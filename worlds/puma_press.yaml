name: puma_press
description: >-
  PUMA 560 with a ball probe pressing 10 N on a table top for 3 s (khatib (17-19), Fig. 2): the
  vertical row is force-controlled around a wrist force/torque sensor, the other five rows hold
  the probe's position and orientation. The force ramps up over 0.5 s from 2 cm above the table,
  which is Hunt-Crossley compliant with friction; the table's height and place are drawn from the
  seed.
include: common/puma560.yaml
robot:
  urdf: robots/puma560_probe.urdf
  frame: probe
  # The probe 2 cm above the table top, pointing straight down.
  q0: [0.3048, 0.4491, -3.3388, 0, -0.2519, -2.8368]
simulation:
  duration: 5
controller:
  task: pose
sensors:
  - {type: force_torque, frame: probe, noise: 0.05, bandwidth: 200}
obstacles:
  table:
    type: box
    size: [0.5, 0.8, 0.05]
    position: [0.55, 0.0, 0.275]
    random: {position: [0.02, 0.02, 0.005]}
    solid: true
    contact: {stiffness: 1.0e6, damping: 10, friction: 0.3}
  floor: {type: plane, position: [0, 0, 0]}
goals:
  # Hold x, y and the orientation; press down with 10 N (the force the probe applies).
  - position: [0.5, 0.0, 0.31]
    orientation: [0, 1, 0, 0]
    tolerance: 0.005
    dwell: 4.5
    force: {value: [0, 0, -10], profile: ramp, time: 0.5, gain: 1, damping: 100}
success:
  within: 5
  max_force_rms_error: 0.5
  # FIRAS keeps every other link off the table while the probe presses on it.
  min_clearance: 0.02
