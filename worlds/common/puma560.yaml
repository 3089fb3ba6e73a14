# The PUMA 560 as the bundled PUMA worlds use it. Not a world by itself: a world includes it
# (include: common/puma560.yaml) and adds obstacles, goals and success criteria.
robot:
  urdf: ../robots/puma560.urdf
  # The operational point is the wrist centre: the arm (joints 1-3) places it, and the wrist
  # joints (4-6), which do not move it, stay in the null space held by the posture.
  frame: link6
  # Upper arm raised, forearm forward and down, wrist straight; the hand 0.9 m to the front right.
  q0: [-0.7, 0.5, -2.5, 0, 0, 0]
  # The motors behind the gears, as the arm was built: reflected rotor inertia Jm·G² of Corke's
  # Puma560 table (shared/robots/README.md §1.4, core/joint_drives.hpp), 0.17-2.3 kg·m² per joint.
  armature: puma560
simulation:
  duration: 6
  # The COSMOS 1987 servo (225 Hz) and dynamic-coefficient (100 Hz) rates, khatib §7.
  rates: cosmos1987
fields:
  rho0: 0.12
  self_collision:
    # Primitives that stay within a few centimetres of each other by design (the wrist cylinders
    # around the spherical wrist, the shoulder above the base): never checked.
    disabled_pairs: [[link3, link5], [link3, link6], [link4, link6], [base_link, link2]]
