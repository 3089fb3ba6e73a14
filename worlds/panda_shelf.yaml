name: panda_shelf
description: >-
  Meshes: a Panda on a 0.5 m pedestal between a table and a shelf picks from a bin on the table
  and places into the shelf's middle compartment. Table, shelf and bin are triangle meshes (worlds/meshes):
  the bin and the shelf general (non-convex) meshes, the table its convex hull.
robot:
  urdf: robots/panda.urdf
  frame: panda_link8
  base: {position: [0, 0, 0.5]}
  # The hand above the bin, pointing down.
  q0: [-0.38, -0.3, 0, -2.0, 0, 1.7, 0.785]
simulation:
  duration: 8
  # General meshes go through FCL's mesh distance (libccd GJK at the leaves, ~100 µs a pair): the
  # servo at 250 Hz, the dynamic coefficients, the proximity set and the fields at 125 Hz.
  rates: {servo: 250, coefficients: 125}
  proximity: coefficients
obstacles:
  # Table top 0.76 m high, from x = 0.25 m to 1.45 m in front of the robot.
  table: {type: mesh, file: meshes/table.stl, convex: true, position: [0.85, 0, 0]}
  # A narrow region of influence inside the bin: the wrist sits 9 cm beside the hand.
  bin: {type: mesh, file: meshes/bin.dae, position: [0.5, -0.2, 0.76], field: {rho0: 0.04}}
  # Shelf to the robot's left, its open side toward the robot; boards at 0.55 m and 1.1 m.
  shelf: {type: mesh, file: meshes/shelf.obj, position: [0.05, 0.62, 0]}
fields:
  rho0: 0.08
# Pick and place through waypoints: into the bin, out again, in front of the shelf, into the
# compartment between the boards at 0.55 m and 1.1 m.
goals:
  - {position: [0.5, -0.2, 0.9], tolerance: 0.02, dwell: 0.3}
  - {position: [0.5, -0.2, 1.1], tolerance: 0.03}
  - {position: [0.05, 0.3, 0.85], tolerance: 0.03}
  - {position: [0.05, 0.49, 0.85], tolerance: 0.03}
success:
  within: 8
  min_clearance: 0.005
