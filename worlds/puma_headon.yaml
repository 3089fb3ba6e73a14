name: puma_headon
description: >-
  PUMA 560 sweeping from right to left while a ball comes head-on along its path at 0.5 m/s,
  7 cm above the hand's straight line: the field ducks the arm under it and lets it pass.
include: common/puma560.yaml
simulation:
  duration: 8
obstacles:
  ball:
    type: sphere
    radius: 0.06
    # Meets the hand near y = −0.08 at t ≈ 1.8 s.
    position: [0.52, 0.8, 0.66]
    motion: {type: constant_velocity, velocity: [0, -0.5, 0]}
    random: {position: [0.02, 0.02, 0.02]}
goals:
  - position: [0.55, 0.45, 0.5]
success:
  within: 8
  min_clearance: 0.01
