// occupiedLeafCubes: the occupied leaves of a map rasterized from one aligned box tile that box
// exactly — every finest voxel centre inside the box lies in exactly one leaf cube, none outside.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "collision/occupancy_map.hpp"

namespace cosmos {
namespace {

TEST(OccupiedLeafCubes, TileTheRasterizedBoxExactly) {
  constexpr double resolution = 0.04;  // [m]
  const Vector3 lower(0.16, -0.08, 0.0), upper(0.48, 0.08, 0.24);
  const std::string path = testing::TempDir() + "cosmos_occupied_leaves.bt";
  const int written = makeOccupancyMap(
      {{Shape::box(0.16, 0.08, 0.12), SE3{Matrix3::Identity(), 0.5 * (lower + upper)}}}, resolution,
      path);
  const auto map = loadOccupancyMap(path);
  const std::vector<OccupiedLeaf> leaves = occupiedLeafCubes(*map);
  ASSERT_EQ(static_cast<int>(leaves.size()), map->occupiedLeaves);
  EXPECT_EQ(static_cast<int>(leaves.size()), written);
  double volume = 0.0;
  for (const OccupiedLeaf& leaf : leaves) {
    const double k = std::log2(leaf.edge / resolution);  // a leaf pruned k levels up
    EXPECT_NEAR(k, std::round(k), 1e-9) << leaf.edge;
    volume += std::pow(leaf.edge, 3);
  }
  EXPECT_NEAR(volume, (upper - lower).prod(), 1e-12);
  // Every finest voxel centre of the box and two voxels around it: covered once inside, never
  // outside.
  for (double x = lower.x() - 0.08 + resolution / 2; x < upper.x() + 0.08; x += resolution)
    for (double y = lower.y() - 0.08 + resolution / 2; y < upper.y() + 0.08; y += resolution)
      for (double z = lower.z() - 0.08 + resolution / 2; z < upper.z() + 0.08; z += resolution) {
        const Vector3 p(x, y, z);
        int covering = 0;
        for (const OccupiedLeaf& leaf : leaves)
          covering += ((p - leaf.center).cwiseAbs().array() < leaf.edge / 2).all();
        const bool inside = (p.array() > lower.array()).all() && (p.array() < upper.array()).all();
        EXPECT_EQ(covering, inside ? 1 : 0) << p.transpose();
      }
}

}  // namespace
}  // namespace cosmos
