// The Panda with its hand and the SRDF self-collision exclusions, and a small scene, shared by the
// planner tests.
#pragma once

#include <string>

#include "collision/collision_model.hpp"
#include "core/model.hpp"

namespace cosmos::test {

const std::string kPandaHand = std::string(COSMOS_ROBOTS_DIR) + "/panda_hand.urdf";

/// The Panda with hand and no obstacle. Self pairs: the "Never" pairs of the Panda SRDF
/// (robowflex_resources / VAMP panda.srdf, listed in shared/benchmarks/mbm/panda_spheres.json)
/// are excluded; its "Adjacent" pairs are parent-child or one body here.
struct PandaWorld {
  Model model;
  CollisionModel robot;
  PandaWorld();
};

const PandaWorld& panda();

/// The Panda's "ready" configuration [0, −0.785, 0, −2.356, 0, 1.571, 0.785] with joint 1 at q1.
VectorX ready(double q1 = 0.0);

/// A wall in front of the robot, between ready(−1.2) and ready(1.2): the straight joint-space
/// motion between them sweeps the hand through it.
CollisionModel wallWorld();

}  // namespace cosmos::test
