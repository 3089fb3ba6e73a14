// Models and random states shared by the core tests.
#pragma once

#include <functional>
#include <random>
#include <string>
#include <vector>

#include "core/model.hpp"

namespace cosmos::test {

/// Loads worlds/robots/NAME.
Model loadRobot(const std::string& file);

/// A model made on demand, named for test output.
struct NamedModel {
  std::string name;
  std::function<Model()> make;
};
/// Every bundled robot of worlds/robots/, named by file stem.
std::vector<NamedModel> bundledRobots();

/// A random kinematic tree of `bodies` moving bodies (revolute and prismatic joints on random axes,
/// random placements, random physically consistent inertias), optionally on a floating base.
Model randomTree(std::mt19937& rng, int bodies, bool floatingBase);

/// `arms` random serial arms of `bodiesPerArm` bodies each (joints and inertias as randomTree), all
/// hanging from the root or from the floating base: one arm is a chain, two a branching tree.
/// Frames as randomTree: one per body, named by body, and "tool" on the last body.
Model randomArms(std::mt19937& rng, int arms, int bodiesPerArm, bool floatingBase);

/// q within the joint limits (finite ones; ±π otherwise), a random unit quaternion for a floating
/// base.
VectorX randomConfiguration(const Model& model, std::mt19937& rng);
/// Uniform in [−scale, scale]ⁿ.
VectorX randomVector(int n, std::mt19937& rng, double scale = 1.0);

}  // namespace cosmos::test
