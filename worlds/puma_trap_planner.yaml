name: puma_trap_planner
description: >-
  The local minimum of puma_trap freed by the planner (khatib §6): the straight joint-space route
  to the goal runs through the wall, so OMPL plans a route around it before the arm moves, and the
  velocity-limited attractor visits its waypoints while FIRAS keeps every link clear.
include: puma_trap.yaml
simulation:
  duration: 10
planner:
  enabled: auto
  # 4 cm: the route keeps every link well clear of the wall, whose field then barely acts on it.
  clearance: 0.04
success:
  within: 10
  expect: pass
  reason: ~
