name: panda_figure8
description: >-
  The 7-DOF Panda drawing the figure 8 of nakanishi §6.1 (0.225 m, 4 s per cycle, vertical plane)
  past a ball beside the figure: the field pushes the hand and forearm off the ball while the
  operational-space controller keeps tracking.
robot:
  urdf: robots/panda.urdf
  frame: panda_link8
  q0: [0, -0.3, 0, -2.0, 0, 1.7, 0.785]
simulation:
  duration: 8
controller:
  law: khatib
  # Stiffer than the default (ω = 20 rad/s, critically damped): the field's push on the arm
  # is a disturbance the task rejects.
  gains: {kp: 400, kd: 40}
trajectory:
  type: figure8
  center: [0.46486, 0, 0.584603]
  period: 4
  cycles: 2
obstacles:
  ball:
    type: sphere
    radius: 0.05
    position: [0.40, 0.22, 0.60]
fields:
  rho0: 0.1
success:
  rms_tracking_error: 0.008
  max_tracking_error: 0.025
  min_clearance: 0.02
