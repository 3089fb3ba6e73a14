name: puma_room
description: >-
  An OctoMap room (worlds/maps/room.bt, 2 cm voxels, made from room.scene by cosmos-make-map): the
  PUMA 560 on its plinth reaches over the table and comes back past the pillar, the voxels of the
  floor, table and pillar all pushing on the arm.
include: common/puma560.yaml
robot:
  # The maps's robot stands at its origin on a 4 cm plinth that is not in the map.
  base: {position: [0, 0, 0.04]}
simulation:
  duration: 10
  # ~0.1 ms per exact occupancy query over the arm's primitives: the proximity set and the fields
  # at the 100 Hz coefficient rate.
  proximity: coefficients
obstacles:
  # A region of influence of 7 cm: the wrist links sweep 7-8 cm over the table top, so the table
  # pushes on them all the way (an 8 cm range held the wrist centre, with the PUMA's rotors, 1.7 cm
  # above goal 1: an occupancy map gets no goal-consistent range, app/run/episode.cpp).
  room: {type: octomap, file: maps/room.bt, field: {rho0: 0.07}}
# Over the table from left to right, 10 cm above its top (z = 0.42), then back past the pillar.
goals:
  - {position: [0.75, 0.3, 0.52], tolerance: 0.015}
  - {position: [0.75, -0.3, 0.52], tolerance: 0.015}
  - {position: [0.45, -0.5, 0.7], tolerance: 0.01}
success:
  within: 10
  min_clearance: 0.05
