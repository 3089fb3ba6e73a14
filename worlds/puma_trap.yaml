# A local minimum of the potential field: the same arm and goal as puma_box.yaml, with the box
# square on the way. The attractor's pull and the box's repulsion balance and the arm stops 5 cm
# from the box, short of the goal (without the field, eta: 0, it would go straight through). The
# planner (planner/, the world's planner section) is what frees it; until a world enables it,
# this world is expected to fail.
name: puma_trap
description: a box square on the way traps the pure potential field in a local minimum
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
  box: {type: box, size: [0.16, 0.16, 0.16], position: [0.64, -0.25, 0.6]}
goals:
  - position: [0.45, -0.35, 0.3]
    tolerance: 0.01
success:
  within: 6
  min_clearance: 0.02
  expect: fail
  reason: local minimum of the potential field; needs the planner
