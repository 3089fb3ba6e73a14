name: puma_oscillating
description: >-
  PUMA 560 sweeping between two balls that oscillate across its path (0.18 m at 0.3 and 0.4 Hz)
  at the COSMOS 1987 servo rate: the field pushes on the wrist links near q5 = 0, where a barrier
  stiffer than the 225 Hz servo can hold would throw the wrist against its limits (the stiffness
  bound keeps every barrier within it; it matters most for the arm without its rotors).
include: common/puma560.yaml
simulation:
  duration: 8
obstacles:
  ball_a:
    type: sphere
    radius: 0.06
    position: [0.536, -0.407, 0.615]
    motion: {type: sinusoid, amplitude: [0, 0.18, 0], frequency: 0.3}
    random: {position: [0.03, 0.03, 0.03]}
  ball_b:
    type: sphere
    radius: 0.06
    position: [0.563, 0.107, 0.52]
    motion: {type: sinusoid, amplitude: [0, 0.18, 0], frequency: 0.4, phase: 1.0}
    random: {position: [0.03, 0.03, 0.03]}
  floor: {type: plane, position: [0, 0, 0]}
goals:
  - position: [0.55, 0.45, 0.5]
success:
  within: 8
  min_clearance: 0.02
  no_saturation: true
