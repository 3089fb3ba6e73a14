include: space_grasp.yaml
name: space_grasp_model_error
description: >-
  space_grasp with a 20 % model error: the controller's masses, centres of mass and inertias
  scaled by factors in [0.8, 1.2] drawn from the seed (core/model_error.hpp), the plant exact; the
  free-floating base is still unactuated (worlds/README.md compares it with the perfect model).
robot:
  model_error: 0.2
