name: panda_table_contact
description: >-
  Contact made and released (mistry §II, constraints with from/until): a Panda's hand rests on a
  table 0.585 m high, is held flat on it from 1 s until 3 s — the plant and the fa law hold the
  flange's height and both tilts (constraints [z, rx, ry]) — while the task slides it 20 cm
  along the table, then is released and lifted 15 cm off it; FIRAS keeps the forearm off a ball
  hanging above the path.
robot:
  urdf: robots/panda.urdf
  frame: panda_link8
  # The hand pointing down, its flange at (0.465, 0, 0.585) on the table.
  q0: [0, -0.3, 0, -2.0, 0, 1.7, 0.785]
simulation:
  duration: 5
controller:
  law: fa
constraints:
  # Held where the hand is at 1 s (no `where`: contact made at its placement then); while held,
  # the task controls x and y only, z is the constraint's.
  - {frame: panda_link8, directions: [z, rx, ry], from: 1, until: 3}
obstacles:
  # The forearm (panda_link5) rises to 1.5 cm from it during the lift.
  ball: {type: sphere, radius: 0.05, position: [0.27, 0.18, 0.85]}
goals:
  # At rest on the table until the contact is made.
  - {position: [0.465, 0, 0.5846], tolerance: 0.01, dwell: 1.1}
  # Slid along the table while held, and kept there until the release at 3 s.
  - {position: [0.45, 0.2, 0.5846], tolerance: 0.01, dwell: 1.2}
  # Lifted off the table once released.
  - {position: [0.45, 0.2, 0.735], tolerance: 0.01}
success:
  within: 5
  min_clearance: 0.01
