include: space_grasp.yaml
name: space_grasp_thrusters
description: >-
  space_grasp with thrusters: the same grasp of the drifting, tumbling target with the base
  free-flying (its floating joint actuated), for comparison with the free-floating world
  (worlds/README.md): the base wrench replaces the reaction the joints put on the base, the
  momentum is no longer conserved.
robot:
  base: free_flying
