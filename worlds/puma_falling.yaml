name: puma_falling
description: >-
  PUMA 560 sweeping from right to left while a ball falls at 0.5 m/s through its path: the
  time-varying field moves the arm out from under it (the braking look-ahead takes the ball's
  approach speed into the barrier, fields/README.md).
include: common/puma560.yaml
simulation:
  duration: 8
obstacles:
  ball:
    type: sphere
    radius: 0.07
    # Over the hand's straight line when the hand gets there (t ≈ 1.7 s), falling.
    position: [0.52, -0.1, 1.47]
    motion: {type: constant_velocity, velocity: [0, 0, -0.5]}
    random: {position: [0.03, 0.03, 0.03]}
goals:
  - position: [0.55, 0.45, 0.5]
success:
  within: 8
  min_clearance: 0.01
