name: panda_window
description: >-
  A thin wall (1 cm) with a window: the Panda with its hand reaches from its ready pose through a
  30 cm × 30 cm window to a point 15 cm behind the wall, the planner routing the goal. The wall's
  far side is a centimetre behind its near side: a link pushed past the middle would meet the
  field of the far side (fields/README.md, "Clutter").
robot:
  urdf: robots/panda_hand.urdf
  frame: panda_hand_tcp
  q0: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
simulation:
  duration: 10
obstacles:
  # The wall across x = 0.55 m, 1 m wide and 1 m high; the window from y = −0.15 to 0.15 m and
  # z = 0.37 to 0.67 m, placed within ±1 cm by the seed.
  below: {type: box, size: [0.01, 1.0, 0.37], position: [0.55, 0, 0.185]}
  above: {type: box, size: [0.01, 1.0, 0.33], position: [0.55, 0, 0.835]}
  left: {type: box, size: [0.01, 0.35, 0.30], position: [0.55, 0.325, 0.52],
         random: {position: [0, 0.01, 0]}}
  right: {type: box, size: [0.01, 0.35, 0.30], position: [0.55, -0.325, 0.52],
          random: {position: [0, 0.01, 0]}}
fields:
  rho0: 0.1
planner:
  enabled: always
goals:
  - {position: [0.70, 0.0, 0.52], tolerance: 0.02, dwell: 0.2}
success:
  within: 10
  min_clearance: 0.0001
