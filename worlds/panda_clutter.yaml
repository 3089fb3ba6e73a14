name: panda_clutter
description: >-
  Clutter: a Panda with its hand reaches among fourteen thin posts (2-4 cm across) and four small
  cubes on a table, to a point between four posts 12 cm above the top, then to another beside a
  cube, the planner routing every goal. Routes pass a centimetre from the posts, where the
  goal-consistent ranges compress their barriers to a few millimetres; the braking look-ahead and
  the law yielding to the barriers (fields/barrier_yield.hpp) keep every link out of them.
robot:
  urdf: robots/panda_hand.urdf
  frame: panda_hand_tcp
  # The hand pointing down, to the robot's left of the table.
  q0: [1.2, -0.3, 0, -2.0, 0, 1.7, 0.785]
simulation:
  duration: 14
obstacles:
  # Top 0.3 m high, from x = 0.35 m to 0.85 m in front of the robot.
  table: {type: box, size: [0.5, 0.8, 0.3], position: [0.6, 0, 0.15]}
  # Posts 25 cm tall standing on the top, radius 1-2 cm; posts 6-14 placed within ±1 cm by the
  # seed.
  post1: {type: cylinder, radius: 0.010, length: 0.25, position: [0.48, -0.12, 0.425]}
  post2: {type: cylinder, radius: 0.015, length: 0.25, position: [0.48, 0.12, 0.425]}
  post3: {type: cylinder, radius: 0.012, length: 0.25, position: [0.72, -0.12, 0.425]}
  post4: {type: cylinder, radius: 0.020, length: 0.25, position: [0.72, 0.12, 0.425]}
  post5: {type: cylinder, radius: 0.010, length: 0.25, position: [0.60, -0.26, 0.425]}
  post6: {type: cylinder, radius: 0.015, length: 0.25, position: [0.60, 0.26, 0.425],
          random: {position: [0.01, 0.01, 0]}}
  post7: {type: cylinder, radius: 0.012, length: 0.25, position: [0.40, 0.0, 0.425],
          random: {position: [0.01, 0.01, 0]}}
  post8: {type: cylinder, radius: 0.010, length: 0.25, position: [0.82, 0.0, 0.425],
          random: {position: [0.01, 0.01, 0]}}
  post9: {type: cylinder, radius: 0.018, length: 0.25, position: [0.45, -0.32, 0.425],
          random: {position: [0.01, 0.01, 0]}}
  post10: {type: cylinder, radius: 0.010, length: 0.25, position: [0.45, 0.32, 0.425],
          random: {position: [0.01, 0.01, 0]}}
  post11: {type: cylinder, radius: 0.014, length: 0.25, position: [0.78, -0.30, 0.425],
          random: {position: [0.01, 0.01, 0]}}
  post12: {type: cylinder, radius: 0.012, length: 0.25, position: [0.78, 0.30, 0.425],
          random: {position: [0.01, 0.01, 0]}}
  post13: {type: cylinder, radius: 0.010, length: 0.25, position: [0.62, -0.40, 0.425],
          random: {position: [0.01, 0.01, 0]}}
  post14: {type: cylinder, radius: 0.016, length: 0.25, position: [0.62, 0.40, 0.425],
          random: {position: [0.01, 0.01, 0]}}
  cube1: {type: box, size: [0.03, 0.03, 0.03], position: [0.55, 0.08, 0.315]}
  cube2: {type: box, size: [0.04, 0.02, 0.03], position: [0.66, -0.2, 0.315], rpy: [0, 0, 0.6]}
  cube3: {type: box, size: [0.02, 0.04, 0.04], position: [0.52, -0.22, 0.32]}
  cube4: {type: box, size: [0.03, 0.03, 0.02], position: [0.7, 0.21, 0.31]}
fields:
  rho0: 0.1
planner:
  enabled: always
goals:
  # Between posts 1-4, 14 cm above the top.
  - {position: [0.58, 0.0, 0.44], tolerance: 0.02, dwell: 0.2}
  # Between posts 1, 5 and 9, 13 cm above cube 3.
  - {position: [0.54, -0.19, 0.47], tolerance: 0.02}
success:
  within: 14
  min_clearance: 0.0001
