name: puma_passive_wrist
description: >-
  Underactuated control (mistry §III): the PUMA 560 with its wrist joint 4 unpowered (robot.passive)
  moves its wrist centre between two goals under the uan law, whose minimum-norm null-space torque
  (mistry (20)) puts nothing on joint 4: that joint moves only as the dynamics couple it to the
  arm's motion (about 0.01 rad here).
include: common/puma560.yaml
robot:
  passive: [joint4]
simulation:
  duration: 8
controller:
  law: uan
obstacles:
  floor: {type: plane, position: [0, 0, 0]}
goals:
  - position: [0.55, -0.25, 0.55]
    tolerance: 0.01
    dwell: 0.2
  - position: [0.45, 0.15, 0.5]
    tolerance: 0.01
success:
  within: 8
  min_clearance: 0.02
