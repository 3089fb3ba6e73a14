name: puma_sphere
description: >-
  PUMA 560 avoiding a sphere that crosses its path: while the hand sweeps from right to left, a
  ball rolls outward through the sweep; the time-varying field (khatib §6) lifts the arm over it.
include: common/puma560.yaml
simulation:
  duration: 8
obstacles:
  ball:
    type: sphere
    radius: 0.08
    position: [0.35, -0.05, 0.62]
    motion:
      type: waypoints
      waypoints:
        - {t: 0.5, position: [0.35, -0.05, 0.62]}
        - {t: 4.5, position: [0.95, -0.05, 0.62]}
    random: {position: [0.03, 0.03, 0.03]}
goals:
  - position: [0.55, 0.45, 0.5]
success:
  within: 8
  min_clearance: 0.02
  no_saturation: true
