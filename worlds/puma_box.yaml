name: puma_box
description: >-
  PUMA 560 reaching around a box (COSMOS 1985 style): the hand goes from one side of a box to the
  other and back, the FIRAS field lifting the wrist over the box on the way.
include: common/puma560.yaml
simulation:
  duration: 10
obstacles:
  box:
    type: box
    size: [0.2, 0.2, 0.3]
    position: [0.62, -0.05, 0.45]
    random: {position: [0.02, 0.02, 0]}
  floor: {type: plane, position: [0, 0, 0]}
goals:
  - position: [0.55, 0.45, 0.5]
    tolerance: 0.01
    dwell: 0.2
  - position: [0.5, -0.55, 0.55]
    tolerance: 0.01
success:
  within: 10
  min_clearance: 0.02
  no_saturation: true
