#include "test_world.hpp"

#include "core/urdf.hpp"

namespace cosmos::test {

PandaWorld::PandaWorld() : model(loadUrdf(kPandaHand)) {
  CollisionOptions options;
  for (const char* other : {"panda_link2", "panda_link3", "panda_link4"})
    options.disabledLinkPairs.emplace_back("panda_link0", other);
  for (const char* other : {"panda_link3", "panda_link4"})
    options.disabledLinkPairs.emplace_back("panda_link1", other);
  for (const char* other : {"panda_link4", "panda_link6"})
    options.disabledLinkPairs.emplace_back("panda_link2", other);
  for (const char* other : {"panda_link5", "panda_link6", "panda_link7"})
    options.disabledLinkPairs.emplace_back("panda_link3", other);
  for (const char* other : {"panda_link6", "panda_link7"})
    options.disabledLinkPairs.emplace_back("panda_link4", other);
  for (const char* hand : {"panda_hand", "panda_leftfinger", "panda_rightfinger"})
    for (const char* link : {"panda_link3", "panda_link4", "panda_link6"})
      options.disabledLinkPairs.emplace_back(hand, link);
  robot = loadCollisionModel(model, kPandaHand, options);
}

const PandaWorld& panda() {
  static const PandaWorld world;
  return world;
}

VectorX ready(double q1) {
  VectorX q(7);
  q << q1, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  return q;
}

CollisionModel wallWorld() {
  CollisionModel world = panda().robot;
  world.addObstacle("wall", Shape::box(0.05, 0.15, 0.35), {Matrix3::Identity(), {0.35, 0.0, 0.35}});
  world.addObstacle("floor", Shape::halfSpace(), {Matrix3::Identity(), {0.0, 0.0, -0.2}});
  return world;
}

}  // namespace cosmos::test
