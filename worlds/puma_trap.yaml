name: puma_trap
description: >-
  A local minimum of the pure potential field: a wide wall stands square across the straight line
  from the hand to the goal. The attractor pulls the hand into the wall, the FIRAS field pushes it
  back, and the two balance in front of the wall: the arm stalls for over a second. The planner
  (planner/) frees it with intermediate goals around the wall (puma_trap_planner.yaml); without it
  the criteria are expected to fail. (With the PUMA's rotors the stalled arm later creeps round the
  wall's near edge, reaching the goal at 5.9 s: the run stops at 5 s.)
include: common/puma560.yaml
simulation:
  duration: 5
obstacles:
  wall:
    type: box
    size: [0.6, 0.04, 0.8]
    position: [0.72, -0.05, 0.5]
goals:
  - position: [0.5, 0.45, 0.6]
success:
  within: 5
  min_clearance: 0.02
  expect: fail
  reason: a pure potential field stalls in front of the wall (local minimum); needs the planner
