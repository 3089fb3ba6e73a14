name: puma_table_goal
description: >-
  PUMA 560 placing its wrist centre 8-10 cm above a table top, well inside the table's FIRAS range
  (ρ0 = 12 cm), then a second goal 7-9 cm above it further along (goals drawn from the seed). Without goal-consistent ranges the
  barrier holds the wrist about 4 cm short of the goal; with them (the default, planner
  goal_range_fraction 0.5) each goal's IK configuration compresses the table pairs so that the
  field's equilibrium is the goal, while the table keeps its barrier on the way.
include: common/puma560.yaml
simulation:
  duration: 8
obstacles:
  table:
    type: box
    size: [0.5, 1.0, 0.05]
    position: [0.6, 0.0, 0.3]
    random: {position: [0.02, 0.02, 0]}
  floor: {type: plane, position: [0, 0, 0]}
goals:
  - position: [0.55, 0.15, 0.415]
    tolerance: 0.01
    dwell: 0.2
    random: {position: [0.03, 0.03, 0.01]}
  - position: [0.5, -0.2, 0.405]
    tolerance: 0.01
    random: {position: [0.03, 0.03, 0.01]}
success:
  within: 8
  min_clearance: 0.005
