name: panda_insert
description: >-
  Peg-in-hole (khatib (17-19), Fig. 2): a Panda with a 20 mm peg (a capsule on the flange)
  inserts it 5 cm into a 21 mm square hole (1 mm clearance) from 2 mm beside the hole's axis.
  The lateral rows are force-controlled at F_d = 0 around a force/torque sensor at the peg's
  tip, so the peg gives way to the rim (its round end is the chamfer) and to the walls; the
  vertical row and the orientation move it straight down. The start and the sensor noise are
  drawn from the seed.
robot:
  urdf: robots/panda_peg.urdf
  frame: panda_peg_tip
  # The peg pointing down, its tip 5 mm above the block and 2 mm beside the hole's axis in x.
  q0: [0.08302, -0.18232, -0.07735, -2.08335, -0.01481, 1.90152, 0.01176]
  # About ±0.5 mm of the tip in y and ±0.2 mm in x around the 2 mm offset.
  random:
    q0: [0.001, 0.0005, 0.001, 0.0005, 0.001, 0.0005, 0.001]
simulation:
  duration: 6
controller:
  task: pose
fields:
  v_max: 0.05
sensors:
  - {type: force_torque, frame: panda_peg_tip, noise: 0.05, bandwidth: 200}
# The block, 8 cm thick with its top at z = 0.40, around a 21 mm square opening centred on
# (0.5, 0): four solid boxes, the x walls 21 mm apart, the y walls between them.
obstacles:
  wall_px:
    type: box
    size: [0.0895, 0.2, 0.08]
    position: [0.55525, 0.0, 0.36]
    solid: true
    contact: {stiffness: 1.0e6, damping: 10, friction: 0.2}
  wall_nx:
    type: box
    size: [0.0895, 0.2, 0.08]
    position: [0.44475, 0.0, 0.36]
    solid: true
    contact: {stiffness: 1.0e6, damping: 10, friction: 0.2}
  wall_py:
    type: box
    size: [0.021, 0.0895, 0.08]
    position: [0.5, 0.05525, 0.36]
    solid: true
    contact: {stiffness: 1.0e6, damping: 10, friction: 0.2}
  wall_ny:
    type: box
    size: [0.021, 0.0895, 0.08]
    position: [0.5, -0.05525, 0.36]
    solid: true
    contact: {stiffness: 1.0e6, damping: 10, friction: 0.2}
goals:
  # The tip 5 cm below the block's top where the hole is believed to be, 2 mm beside its true
  # axis: x and y are force rows (F_d = 0), so only the rim and the walls move the peg sideways.
  - position: [0.502, 0.0, 0.35]
    orientation: [0, 1, 0, 0]
    tolerance: 0.002
    dwell: 0.3
    force: {value: [0, 0, 0], axes: [1, 1, 0], gain: 1, damping: 20}
success:
  within: 6
  # During the force goal the hand (panda_link7's body, which carries the peg) has no FIRAS
  # barrier against the solid walls — it would hold the peg out of the hole — and its contact
  # with them is no collision; every other link keeps its barrier and this clearance.
  min_clearance: 0.005
