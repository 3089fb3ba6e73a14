# The PUMA 560 reaching around a box (COSMOS 1985 style): on the way from the start to the goal
# the forearm and wrist would pass through the box (without the field, eta: 0, link5 goes 5.8 cm
# into it); FIRAS repulsion on every link and the velocity-limited attractor carry the arm around
# it. See worlds/SCHEMA.md for every key.
name: puma_box
description: PUMA 560 reaching around a box on its straight-line path
robot:
  urdf: robots/puma560.urdf
  frame: flange
  q0: [0, 0.6, -2.2, 0, 0.8, 0]
simulation:
  duration: 6
  rates: cosmos1987
fields:
  eta: 0.002
  rho0: 0.12
  v_max: 0.4
  # The wrist primitives sit within millimetres of each other by design.
  self_collision: {enabled: false, disabled_pairs: [[link3, link6], [link4, link6]]}
obstacles:
  box: {type: box, size: [0.16, 0.16, 0.16], position: [0.7, -0.15, 0.5]}
goals:
  - position: [0.45, -0.35, 0.3]
    tolerance: 0.01
success: {within: 6, min_clearance: 0.02}
