name: puma_clutter
description: >-
  Clutter for the PUMA 560: the wrist centre sweeps from right to left past seven thin posts
  (2-3 cm across) standing on both sides of its straight path, four of them carrying small
  cubes, the planner routing the goal when the straight route is blocked.
include: common/puma560.yaml
simulation:
  duration: 10
obstacles:
  # Posts from the floor up to 0.5 m, near the hand's straight line from (0.49, −0.61, 0.68)
  # to (0.55, 0.45, 0.5); each placed within ±1 cm by the seed.
  post1: {type: cylinder, radius: 0.010, length: 0.5, position: [0.62, -0.40, 0.25],
          random: {position: [0.01, 0.01, 0]}}
  post2: {type: cylinder, radius: 0.015, length: 0.5, position: [0.40, -0.30, 0.25],
          random: {position: [0.01, 0.01, 0]}}
  post3: {type: cylinder, radius: 0.012, length: 0.5, position: [0.66, -0.12, 0.25],
          random: {position: [0.01, 0.01, 0]}}
  post4: {type: cylinder, radius: 0.010, length: 0.5, position: [0.42, -0.05, 0.25],
          random: {position: [0.01, 0.01, 0]}}
  post5: {type: cylinder, radius: 0.015, length: 0.5, position: [0.68, 0.12, 0.25],
          random: {position: [0.01, 0.01, 0]}}
  post6: {type: cylinder, radius: 0.010, length: 0.5, position: [0.44, 0.18, 0.25],
          random: {position: [0.01, 0.01, 0]}}
  post7: {type: cylinder, radius: 0.012, length: 0.5, position: [0.66, 0.35, 0.25],
          random: {position: [0.01, 0.01, 0]}}
  # Small cubes on four of the posts.
  cube1: {type: box, size: [0.03, 0.03, 0.03], position: [0.40, -0.30, 0.515]}
  cube2: {type: box, size: [0.04, 0.02, 0.03], position: [0.42, -0.05, 0.515], rpy: [0, 0, 0.6]}
  cube3: {type: box, size: [0.02, 0.04, 0.04], position: [0.44, 0.18, 0.52]}
  cube4: {type: box, size: [0.03, 0.03, 0.02], position: [0.66, -0.12, 0.51]}
  floor: {type: plane, position: [0, 0, 0]}
planner:
  enabled: auto
goals:
  - position: [0.55, 0.45, 0.5]
    tolerance: 0.01
success:
  within: 10
  min_clearance: 0.0001
