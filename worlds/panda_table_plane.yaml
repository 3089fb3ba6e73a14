name: panda_table_plane
description: >-
  Constrained control (mistry §II): a Panda holds its hand flat on a table plane 0.585 m high —
  the plant holds the flange's height and both tilts (constraints [z, rx, ry]) — while the fa law
  moves it 20 cm along the plane (the task's x and y; z is the constraint's) and FIRAS keeps the
  forearm off a ball hanging beside its path.
robot:
  urdf: robots/panda.urdf
  frame: panda_link8
  # The hand pointing down, its flange at (0.465, 0, 0.585): the plane is held there.
  q0: [0, -0.3, 0, -2.0, 0, 1.7, 0.785]
simulation:
  duration: 4
controller:
  law: fa
constraints:
  # Normal translation and the two tilts: the hand slides and turns on the plane only.
  - {frame: panda_link8, directions: [z, rx, ry]}
obstacles:
  # The forearm (panda_link5) passes 2 cm from it.
  ball: {type: sphere, radius: 0.05, position: [0.27, 0.18, 0.8]}
goals:
  # On the plane (the constraint holds z; the goal's z is the plane's).
  - {position: [0.45, 0.2, 0.5846], tolerance: 0.01}
success:
  within: 4
  min_clearance: 0.01
