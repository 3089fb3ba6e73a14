name: space_grasp
description: >-
  The free-floating 24-DOF space robot of abiko §VII in zero gravity: the right hand goes 5 cm to a
  grasp pose beside a floating target body while the head and the base hold their orientations
  (three operational points, the posture in the null space, no base wrench). FIRAS keeps the arms
  off the target. The start posture and the goal are chosen so that the motion stays clear of the
  stack's singular directions (doc/ABIKO.md).
robot:
  urdf: robots/space_robot.urdf
  frame: right_hand
  base: free_floating
  q0: [0, 0, 0, 1, 0, 0, 0,
       -0.515130, 0.407939, -0.454406, 0.083174,
       -0.075526, -0.577502, -0.551243, -0.302534, -0.487738, 0.233788, -0.425556,
       -0.056193, -0.341308, -0.175314, -0.008837, 0.495962, 0.318992, 0.568378]
simulation:
  duration: 3
  stop_at_goal: false
  gravity: [0, 0, 0]
  integrator: rk4
controller:
  posture: {omega: 5}
fields: {rho0: 0.05}
obstacles:
  target:
    type: sphere
    radius: 0.05
    field: {eta: 0.0003}  # weak: the wrist beside the target is the grasp, FIRAS only keeps it off
    position: [-0.6829, -1.1638, 1.4274]
tasks:
  - {frame: right_hand, type: pose}
  - {frame: head, type: orientation, hold: true}
  - {frame: base, type: orientation, hold: true}
goals:
  - position: [-0.748911, -1.097764, 1.361413]
    orientation: [0.705201, 0.532253, -0.455795, 0.107934]
    tolerance: 0.005
    orientation_tolerance: 0.02
    dwell: 0.5
success:
  min_clearance: 0.01
