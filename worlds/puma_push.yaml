name: puma_push
description: >-
  PUMA 560 holding its wrist centre above a box while a push of 60 N drives the wrist down
  onto the box for half a second: the barrier, with the law yielding to it
  (fields/barrier_yield.hpp), keeps the wrist off the box, and the arm returns to its goal.
include: common/puma560.yaml
simulation:
  duration: 5
  pushes:
    - {link: link6, point: [0, 0, 0], force: [0, 0, -60], start: 1.0, end: 1.5}
obstacles:
  box:
    type: box
    size: [0.2, 0.2, 0.3]
    position: [0.55, -0.65, 0.42]
    random: {position: [0.01, 0.01, 0.01]}
  floor: {type: plane, position: [0, 0, 0]}
goals:
  # Where the wrist centre starts (q0 of common/puma560.yaml), held for 2 s after the push.
  - position: [0.487, -0.606, 0.681]
    tolerance: 0.01
    dwell: 2.0
success:
  within: 5
  min_clearance: 0.005
