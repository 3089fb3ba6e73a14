name: panda_floor
description: >-
  A Panda standing on the floor reaches over a table to a point a few centimetres above its top
  and then beside it, the planner routing every goal. Link 1 dips 6 cm into the floor, but joint 1
  turns about the floor's normal: that pair (like the base's) keeps its distance whatever the arm
  does, so the fields, the contacts and the planner all leave it out.
robot:
  urdf: robots/panda.urdf
  frame: panda_link8
  # The hand pointing down above the table's near edge.
  q0: [0, -0.3, 0, -2.0, 0, 1.7, 0.785]
simulation:
  duration: 8
obstacles:
  floor: {type: plane, position: [0, 0, 0]}
  # Top 0.3 m high, from x = 0.4 m to 0.8 m in front of the robot.
  table: {type: box, size: [0.4, 0.8, 0.3], position: [0.6, 0, 0.15]}
fields:
  rho0: 0.1
planner:
  enabled: always
goals:
  # 8 cm above the table top.
  - {position: [0.55, 0.2, 0.38], tolerance: 0.02, dwell: 0.2}
  # Beside the table, 5 cm above its top's height.
  - {position: [0.3, 0.62, 0.35], tolerance: 0.02}
success:
  within: 8
  min_clearance: 0.01
