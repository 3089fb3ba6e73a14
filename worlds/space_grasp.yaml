name: space_grasp
description: >-
  The free-floating 24-DOF space robot of abiko §VII in zero gravity grasps a floating target that
  drifts toward it (3.5 mm/s) and tumbles (0.027 rad/s): the right hand goes through the wait / approach /
  grasp sequence of abiko Fig. 3 — it holds its pose while the target drifts in, moves to a
  pre-grasp pose 3 cm out from the target's grasp frame, then onto the grasp frame and keeps hold
  of it — while the head and the base hold their orientations (three operational points, the
  posture in the null space, no base wrench). FIRAS keeps the arms off the target and off the
  robot itself (self pairs on), through the tasks' null space. The start posture and the goal are
  chosen so that the motion stays clear of the stack's singular directions (doc/ABIKO.md).
robot:
  urdf: robots/space_robot.urdf
  frame: right_hand
  base: free_floating
  q0: [0, 0, 0, 1, 0, 0, 0,
       -0.515130, 0.407939, -0.454406, 0.083174,
       -0.075526, -0.577502, -0.551243, -0.302534, -0.487738, 0.233788, -0.425556,
       -0.056193, -0.341308, -0.175314, -0.008837, 0.495962, 0.318992, 0.568378]
simulation:
  duration: 4
  stop_at_goal: false
  gravity: [0, 0, 0]
  integrator: rk4
controller:
  posture: {omega: 5}
fields: {rho0: 0.05, self_collision: true}
obstacles:
  target:
    type: sphere
    radius: 0.05
    field: {eta: 0.0003}  # weak: the wrist beside the target is the grasp, FIRAS only keeps it off
    position: [-0.6829, -1.1638, 1.4274]
    motion: {type: constant_velocity, velocity: [-0.002, 0.002, -0.002],
             angular_velocity: [0.01, -0.02, 0.015]}
tasks:
  - {frame: right_hand, type: pose}
  - {frame: head, type: orientation, hold: true}
  - {frame: base, type: orientation, hold: true}
# The grasp frame in the target's frame (its frame is the world's at t = 0): 11.4 cm from its
# centre, in the hand's start orientation.
goals:
  # wait: the hand holds its start pose while the target drifts in.
  - position: [-0.778911, -1.067764, 1.331413]
    orientation: &grasp [0.705201, 0.532253, -0.455795, 0.107934]
    tolerance: 0.005
    orientation_tolerance: 0.02
    dwell: 1.0
  # approach: the pre-grasp pose, 3 cm out from the grasp frame, moving with the target.
  - attach: target
    position: [-0.083339, 0.083371, -0.083309]
    orientation: *grasp
    tolerance: 0.01
    dwell: 0.2
  # grasp: onto the grasp frame; the hand keeps hold of it to the end of the run.
  - attach: target
    position: [-0.066011, 0.066036, -0.065987]
    orientation: *grasp
    tolerance: 0.005
    orientation_tolerance: 0.02
    dwell: 0.5
success:
  min_clearance: 0.01
