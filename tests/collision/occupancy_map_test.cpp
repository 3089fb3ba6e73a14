// Occupancy maps: rasterizing primitives, load errors word for word, the occupancy threshold, the
// exact voxel distance against brute force (every occupied leaf, read back independently with
// OctoMap) and against the closed form of a box that rasterizes exactly, no allocation in the
// query, computeProximity with a map obstacle, the dynamicEDT3D field's error bound, and FCL's own
// OcTree distance checked against the same brute force.
#include <fcl/geometry/octree/octree.h>
#include <fcl/narrowphase/detail/gjk_solver_indep.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "collision/collision_model.hpp"
#include "collision/fixtures.hpp"
#include "collision/occupancy_map.hpp"
#include "core/error.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"

namespace cosmos {
namespace {

using test::at;
using test::messageOf;
using test::rotated;
using test::tempPath;

// FCL's own GJK (GST_INDEP) is exact to 1e-11 m for capsule–box and 1e-5 m (the sampling
// here) for cylinder–box, see NarrowPhaseIsExact; the query adds at most 1e-6 m by not opening
// tied cubes (occupancy_map.cpp).
constexpr double kDistanceTol = 1e-5;  // [m]
// EPA depths (penetrating pairs), as in collision_test.cpp.
constexpr double kPenetrationTol = 1e-4;  // [m]
constexpr double kResolution = 0.04;      // [m] of the test maps

// An aligned box whose faces lie on voxel boundaries (multiples of 0.04 and of 0.08), so that its
// voxels fill it exactly: [0.16, 0.48] × [−0.08, 0.08] × [0, 0.24].
const Shape kAlignedBox = Shape::box(0.16, 0.08, 0.12);
const SE3 kAlignedPose = at(0.32, 0.0, 0.12);

std::vector<MapPrimitive> threeShapes() {
  return {{kAlignedBox, kAlignedPose},
          {Shape::box(0.1, 0.1, 0.1), rotated(Vector3(0.2, 0.3, 1.0), 0.5, {-0.4, 0.3, 0.2})},
          {Shape::sphere(0.12), at(0.0, -0.45, 0.3)}};
}

/// The map of threeShapes(), written once.
const std::string& threeShapesMap() {
  static const std::string path = [] {
    const std::string p = tempPath("cosmos_three_shapes.bt");
    makeOccupancyMap(threeShapes(), kResolution, p);
    return p;
  }();
  return path;
}

// ---- Brute force, independent of the flattened octree ------------------------------------------

struct Leaf {
  Vector3 center;
  double half;
};

/// Every occupied leaf of the file, read with OctoMap directly.
std::vector<Leaf> occupiedLeaves(const std::string& path, double threshold) {
  std::unique_ptr<octomap::OcTree> tree;
  if (std::filesystem::path(path).extension() == ".bt") {
    tree = std::make_unique<octomap::OcTree>(0.1);
    EXPECT_TRUE(tree->readBinary(path));
  } else {
    tree.reset(dynamic_cast<octomap::OcTree*>(octomap::AbstractOcTree::read(path)));
  }
  tree->setOccupancyThres(threshold);
  std::vector<Leaf> leaves;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    if (!tree->isNodeOccupied(*it)) continue;
    const octomap::OcTreeKey key = it.getKey();
    const unsigned depth = it.getDepth();
    leaves.push_back({Vector3(tree->keyToCoord(key[0], depth), tree->keyToCoord(key[1], depth),
                              tree->keyToCoord(key[2], depth)),
                      0.5 * it.getSize()});
  }
  return leaves;
}

fcl::Transform3d placement(const SE3& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.R;
  T.translation() = X.p;
  return T;
}

/// Exact signed distance from a shape to a box (half extents `half`) at X_WB: apart, FCL's own
/// GJK (GST_INDEP) on the typed shapes; in contact, computeShapeDistance (EPA).
ShapeDistance exactToBox(const Shape& shape, const SE3& X_WS, const Vector3& half,
                         const SE3& X_WB) {
  const fcl::detail::GJKSolver_indep<double> solver;
  const fcl::Boxd box(2.0 * half);
  const fcl::Transform3d tfS = placement(X_WS), tfB = placement(X_WB);
  const Vector3& s = shape.size;
  ShapeDistance d;
  bool apart = false;
  switch (shape.type) {
    case ShapeType::Sphere:
      apart = solver.shapeDistance(fcl::Sphered(s.x()), tfS, box, tfB, &d.distance, &d.pointOnA,
                                   &d.pointOnB);
      break;
    case ShapeType::Box:
      apart = solver.shapeDistance(fcl::Boxd(2.0 * s), tfS, box, tfB, &d.distance, &d.pointOnA,
                                   &d.pointOnB);
      break;
    case ShapeType::Capsule:
      apart = solver.shapeDistance(fcl::Capsuled(s.x(), s.z()), tfS, box, tfB, &d.distance,
                                   &d.pointOnA, &d.pointOnB);
      break;
    case ShapeType::Cylinder:
      apart = solver.shapeDistance(fcl::Cylinderd(s.x(), s.z()), tfS, box, tfB, &d.distance,
                                   &d.pointOnA, &d.pointOnB);
      break;
    default:
      apart = solver.shapeDistance(fcl::Coned(s.x(), s.z()), tfS, box, tfB, &d.distance,
                                   &d.pointOnA, &d.pointOnB);
      break;
  }
  if (apart && d.distance > 1e-9) return d;
  return computeShapeDistance(shape, X_WS, Shape::box(half.x(), half.y(), half.z()), X_WB);
}

/// Minimum over all occupied leaves (solid cubes) of the exact signed shape–cube distance.
ShapeDistance bruteForce(const std::vector<Leaf>& leaves, const SE3& X_WM, const Shape& shape,
                         const SE3& X_WS) {
  ShapeDistance best;
  best.distance = std::numeric_limits<double>::infinity();
  for (const Leaf& leaf : leaves) {
    const ShapeDistance d = exactToBox(shape, X_WS, Vector3::Constant(leaf.half),
                                       SE3{X_WM.R, X_WM.actPoint(leaf.center)});
    if (d.distance < best.distance) best = d;
  }
  return best;
}

/// Distance from a point to the box [−half, half] of its frame.
double pointToBox(const Vector3& p, const Vector3& half) {
  return (p - p.cwiseMax(-half).cwiseMin(half)).norm();
}

/// Distance from a point to the nearest occupied leaf.
double distanceToLeaves(const std::vector<Leaf>& leaves, const Vector3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Leaf& leaf : leaves)
    best = std::min(best, pointToBox(p - leaf.center, Vector3::Constant(leaf.half)));
  return best;
}

/// Exact capsule–box distance: the distance from the box to the capsule's segment is convex along
/// the segment; ternary search to 1e-15 of its length, less the radius.
double capsuleToBox(const Shape& capsule, const SE3& X_BS, const Vector3& half) {
  const Vector3 a = X_BS.actPoint(Vector3(0, 0, -capsule.size.z() / 2));
  const Vector3 b = X_BS.actPoint(Vector3(0, 0, capsule.size.z() / 2));
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 100; ++k) {
    const double t1 = lo + (hi - lo) / 3, t2 = hi - (hi - lo) / 3;
    if (pointToBox(a + t1 * (b - a), half) < pointToBox(a + t2 * (b - a), half))
      hi = t2;
    else
      lo = t1;
  }
  return pointToBox(a + 0.5 * (lo + hi) * (b - a), half) - capsule.size.x();
}

/// Upper bound on the cylinder–box distance from its surface sampled `n` steps around and along
/// (and n rings on each cap); `spacing` receives the largest step: the bound is within it of exact.
double cylinderToBoxSampled(const Shape& cylinder, const SE3& X_BS, const Vector3& half, int n,
                            double& spacing) {
  const double r = cylinder.size.x(), L = cylinder.size.z();
  spacing = std::max({2.0 * M_PI * r / n, L / n, r / n});
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j < n; ++j) {
      const double angle = 2.0 * M_PI * j / n;
      const Vector3 rim(std::cos(angle), std::sin(angle), 0.0);
      best = std::min(best,
                      pointToBox(X_BS.actPoint(r * rim + Vector3(0, 0, -L / 2 + L * i / n)), half));
      for (const double z : {-L / 2, L / 2})  // the caps
        best = std::min(best, pointToBox(X_BS.actPoint(r * i / n * rim + Vector3(0, 0, z)), half));
    }
  return best;
}

// ---- Rasterizing --------------------------------------------------------------------------------

TEST(MakeOccupancyMap, AlignedBoxFillsExactly) {
  const std::string path = tempPath("cosmos_aligned_box.bt");
  const int leaves = makeOccupancyMap({{kAlignedBox, kAlignedPose}}, kResolution, path);
  // 0.04 voxels merge into 0.08 cubes (the box is aligned to 0.08 but not to 0.16 in y):
  // 4 × 2 × 3 cubes.
  EXPECT_EQ(leaves, 24);
  const auto map = loadOccupancyMap(path);
  EXPECT_EQ(map->occupiedLeaves, 24);
  EXPECT_DOUBLE_EQ(map->resolution, kResolution);
  EXPECT_LT((map->boundsMin - Vector3(0.16, -0.08, 0.0)).norm(), 1e-12);
  EXPECT_LT((map->boundsMax - Vector3(0.48, 0.08, 0.24)).norm(), 1e-12);
  double volume = 0.0;
  for (const Leaf& leaf : occupiedLeaves(path, 0.5)) volume += std::pow(2.0 * leaf.half, 3);
  EXPECT_NEAR(volume, 0.32 * 0.16 * 0.24, 1e-12);
  for (const auto& entry : std::filesystem::directory_iterator(testing::TempDir()))
    EXPECT_EQ(entry.path().string().find(path + ".tmp"), std::string::npos) << entry.path();
}

// Every finest voxel whose centre lies in the primitive is occupied, and no other: checked with the
// primitives' own inequalities.
TEST(MakeOccupancyMap, VoxelCentresInsideArePainted) {
  struct Case {
    const char* name;
    MapPrimitive primitive;
    std::function<bool(const Vector3&)> inside;  // shape frame
  };
  const double r = 0.11, L = 0.3;
  const std::vector<Case> cases = {
      {"sphere",
       {Shape::sphere(r), at(0.01, 0.02, 0.03)},
       [&](const Vector3& p) { return p.norm() <= r; }},
      {"rotated_box",
       {Shape::box(0.1, 0.05, 0.15), rotated(Vector3(1, 2, 3), 0.7, {0.1, 0, 0})},
       [](const Vector3& p) {
         return std::abs(p.x()) <= 0.1 && std::abs(p.y()) <= 0.05 && std::abs(p.z()) <= 0.15;
       }},
      {"cylinder",
       {Shape::cylinder(r, L), rotated(Vector3::UnitX(), 0.4, {0, 0.1, 0})},
       [&](const Vector3& p) { return std::hypot(p.x(), p.y()) <= r && std::abs(p.z()) <= L / 2; }},
      {"capsule",
       {Shape::capsule(r, L), rotated(Vector3::UnitY(), 1.0, {0, 0, 0.2})},
       [&](const Vector3& p) {
         const Vector3 q(0, 0, std::clamp(p.z(), -L / 2, L / 2));
         return (p - q).norm() <= r;
       }},
      {"cone",
       {Shape::cone(r, L), rotated(Vector3::UnitX(), 2.5, {0.05, 0, 0})},
       [&](const Vector3& p) {
         return std::abs(p.z()) <= L / 2 && std::hypot(p.x(), p.y()) <= r * (L / 2 - p.z()) / L;
       }},
  };
  for (const Case& c : cases) {
    const std::string path = tempPath(std::string("cosmos_paint_") + c.name + ".bt");
    makeOccupancyMap({c.primitive}, kResolution, path);
    octomap::OcTree tree(0.1);
    ASSERT_TRUE(tree.readBinary(path));
    int painted = 0;
    for (int i = -12; i < 12; ++i)
      for (int j = -12; j < 12; ++j)
        for (int k = -12; k < 12; ++k) {
          const Vector3 centre = (Vector3(i, j, k) + Vector3::Constant(0.5)) * kResolution;
          const bool inside = c.inside(c.primitive.pose.actInvPoint(centre));
          const octomap::OcTreeNode* node = tree.search(centre.x(), centre.y(), centre.z());
          const bool occupied = node && tree.isNodeOccupied(node);
          EXPECT_EQ(occupied, inside) << c.name << " voxel " << centre.transpose();
          painted += occupied;
        }
    EXPECT_GT(painted, 20) << c.name;
  }
}

TEST(MakeOccupancyMap, Errors) {
  const std::string path = tempPath("cosmos_bad.bt");
  EXPECT_EQ(messageOf([&] { makeOccupancyMap({}, 0.0, path); }),
            path +
                ": occupancy map: resolution 0 m is out of range (must be between 0.0001 and "
                "1000 m) (hint: give the voxel edge in metres)");
  EXPECT_EQ(messageOf([&] { makeOccupancyMap({}, 0.1, tempPath("cosmos_bad.txt")); }),
            tempPath("cosmos_bad.txt") +
                ": occupancy map: unknown occupancy map format '.txt' (hint: name the file .bt "
                "(binary) or .ot (with probabilities))");
  EXPECT_EQ(messageOf([&] {
              makeOccupancyMap({{Shape::halfSpace(), SE3{}}}, 0.1, path);
            }),
            path +
                ": primitive 1 (half-space): cannot be rasterized (hint: use boxes for walls "
                "and floors)");
  EXPECT_EQ(messageOf([&] {
              makeOccupancyMap({{Shape::sphere(0.1), SE3{}}, {Shape::box(0.1, -1, 0.1), SE3{}}},
                               0.1, path);
            }),
            path +
                ": primitive 2 (box): box half-extent y is -1 (must be positive and finite) "
                "(hint: give every size in metres, greater than zero)");
  EXPECT_EQ(messageOf([&] {
              makeOccupancyMap({{Shape::sphere(0.1), SE3{}, 1.5}}, 0.1, path);
            }),
            path + ": primitive 1 (sphere): occupancy must be in (0, 1]");
  const std::string nowhere = tempPath("cosmos_no_such_dir/map.bt");
  EXPECT_EQ(messageOf([&] {
              makeOccupancyMap({{Shape::sphere(0.1), SE3{}}}, 0.1, nowhere);
            }),
            nowhere +
                ": occupancy map: cannot write the file (hint: check that the directory "
                "exists and is writable)");
  EXPECT_FALSE(std::filesystem::exists(path));
}

// ---- cosmos-make-map ----------------------------------------------------------------------------

/// Runs cosmos-make-map; returns its exit code and its standard error in `error`.
int runMakeMap(const std::string& scene, const std::string& output, std::string& error) {
  const std::string errorFile = tempPath("cosmos_make_map.err");
  const std::string command = std::string(COSMOS_MAKE_MAP) + " '" + scene + "' '" + output +
                              "' > /dev/null 2> '" + errorFile + "'";
  const int status = std::system(command.c_str());
  std::ifstream in(errorFile);
  error.assign(std::istreambuf_iterator<char>(in), {});
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The committed room map is what the committed scene makes, byte for byte.
TEST(MakeMapTool, RoomSceneReproducesTheCommittedMap) {
  const std::string maps = std::string(COSMOS_WORLDS_DIR) + "/maps/";
  const std::string output = tempPath("cosmos_room.bt");
  std::string error;
  ASSERT_EQ(runMakeMap(maps + "room.scene", output, error), 0) << error;
  EXPECT_EQ(error, "");  // liboctomap's writeBinary printed " done."
  EXPECT_EQ(fileBytes(output), fileBytes(maps + "room.bt"));
  const auto room = loadOccupancyMap(output);
  EXPECT_DOUBLE_EQ(room->resolution, 0.02);
  EXPECT_LT((room->boundsMin - Vector3(-1.6, -2.1, -0.14)).norm(), 1e-9);
  EXPECT_LT((room->boundsMax - Vector3(2.6, 2.1, 2.46)).norm(), 1e-9);
}

TEST(MakeMapTool, SceneErrorsNameTheLine) {
  struct Case {
    const char* text;
    std::string error;  // after "error: SCENE"
  };
  const std::vector<Case> cases = {
      {"resolution 0.02\nbox 0.1 0.1\n",
       ":2: box: expected 'box HX HY HZ X Y Z [ROLL PITCH YAW]' (hint: lengths in metres and "
       "angles in radians, separated by spaces)"},
      {"box 0.1 0.1 0.1 0 0 0\n",
       ":1: box: comes before the resolution (hint: start the scene with 'resolution EDGE')"},
      {"resolution 0.02\n# a comment\nsphere -1 0 0 0\n",
       ":3: sphere: sphere radius is -1 (must be positive and finite) (hint: the sizes come "
       "first, then the centre)"},
      {"resolution 0.02\npyramid 1 2 3\n",
       ":2: pyramid: unknown statement (hint: one of resolution, box, sphere, cylinder, capsule, "
       "cone)"},
      {"resolution 0.02\n",
       ": scene: no primitive (hint: add a box, sphere, cylinder, capsule or cone)"},
  };
  const std::string scene = tempPath("cosmos_bad.scene");
  for (const Case& c : cases) {
    std::ofstream(scene) << c.text;
    std::string error;
    EXPECT_EQ(runMakeMap(scene, tempPath("cosmos_bad_scene.bt"), error), 2) << c.text;
    EXPECT_EQ(error, "error: " + scene + c.error + "\n") << c.text;
  }
}

// ---- Loading ------------------------------------------------------------------------------------

TEST(LoadOccupancyMap, ErrorsNameTheFileAndTheObstacle) {
  const std::string room = "obstacle 'room'";
  const std::string missing = tempPath("cosmos_missing.bt");
  EXPECT_EQ(messageOf([&] { loadOccupancyMap(missing, room); }),
            missing +
                ": obstacle 'room': file not found (hint: check the path; relative paths "
                "are taken from the working directory)");

  const std::string directory = tempPath("cosmos_map_dir.bt");
  std::filesystem::create_directories(directory);
  EXPECT_EQ(messageOf([&] { loadOccupancyMap(directory, room); }),
            directory + ": obstacle 'room': is a directory, not an occupancy map file");

  const std::string text = tempPath("cosmos_map.yaml");
  std::ofstream(text) << "walls: 4\n";
  EXPECT_EQ(messageOf([&] { loadOccupancyMap(text, room); }),
            text +
                ": obstacle 'room': unknown occupancy map format '.yaml' (hint: give an "
                "OctoMap file: .bt (binary) or .ot (with probabilities))");

  const std::string empty = tempPath("cosmos_empty_file.bt");
  std::ofstream(empty).close();
  EXPECT_EQ(messageOf([&] { loadOccupancyMap(empty, room); }),
            empty + ": obstacle 'room': the file is empty");

  const std::string junk = tempPath("cosmos_junk.bt");
  std::ofstream(junk) << "hello\n";
  EXPECT_EQ(messageOf([&] { loadOccupancyMap(junk, room); }),
            junk +
                ": obstacle 'room': not an OctoMap binary (.bt) file: its first line does not "
                "start with '# Octomap OcTree binary file' (hint: a .ot file must be named "
                ".ot)");

  // A full (.ot) map named .bt, and a binary one named .ot.
  const std::string full = tempPath("cosmos_full.ot");
  makeOccupancyMap(threeShapes(), kResolution, full);
  const std::string fullAsBinary = tempPath("cosmos_full_renamed.bt");
  std::filesystem::copy_file(full, fullAsBinary, std::filesystem::copy_options::overwrite_existing);
  EXPECT_EQ(messageOf([&] { loadOccupancyMap(fullAsBinary, room); }),
            fullAsBinary +
                ": obstacle 'room': not an OctoMap binary (.bt) file: its first line does not "
                "start with '# Octomap OcTree binary file' (hint: a .ot file must be named .ot)");
  const std::string binaryAsFull = tempPath("cosmos_binary_renamed.ot");
  std::filesystem::copy_file(threeShapesMap(), binaryAsFull,
                             std::filesystem::copy_options::overwrite_existing);
  EXPECT_EQ(messageOf([&] { loadOccupancyMap(binaryAsFull, room); }),
            binaryAsFull +
                ": obstacle 'room': not an OctoMap full (.ot) file: its first line does not start "
                "with '# Octomap OcTree file' (hint: a .bt file must be named .bt)");

  // A ColorOcTree is an OctoMap file of another tree type.
  const std::string color = tempPath("cosmos_color.ot");
  octomap::ColorOcTree colored(0.1);
  colored.updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), true);
  {
    testing::internal::CaptureStderr();  // OctoMap announces the write
    ASSERT_TRUE(colored.write(color));
    testing::internal::GetCapturedStderr();
  }
  EXPECT_EQ(messageOf([&] { loadOccupancyMap(color, room); }),
            color +
                ":4: obstacle 'room': tree type 'ColorOcTree' is not supported (supported: "
                "OcTree) (hint: convert it to a plain occupancy OcTree)");

  // Only free space.
  const std::string freeOnly = tempPath("cosmos_free.bt");
  octomap::OcTree free(0.1);
  free.updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), false);
  {
    testing::internal::CaptureStderr();
    ASSERT_TRUE(free.writeBinary(freeOnly));
    testing::internal::GetCapturedStderr();
  }
  EXPECT_EQ(messageOf([&] { loadOccupancyMap(freeOnly, room); }),
            freeOnly +
                ": obstacle 'room': no voxel is occupied at occupancy threshold 0.5 (1 "
                "leaves) (hint: lower the threshold or check that the map is not empty)");

  EXPECT_EQ(messageOf([&] { loadOccupancyMap(threeShapesMap(), room, 1.0); }),
            threeShapesMap() +
                ": obstacle 'room': occupancy threshold is 1 (must be between 0 "
                "and 1) (hint: give a probability, 0.5 by default)");

  CollisionModel world;
  EXPECT_EQ(messageOf([&] { world.addObstacle("room", Shape::occupancyMap(nullptr), SE3{}); }),
            "obstacle 'room': occupancy map shape without a map (hint: make it with "
            "Shape::occupancyMap(loadOccupancyMap(path)))");
}

// ---- Corrupt files: rejected before liboctomap reads them, nothing on standard error ------------

/// A map of one voxel (resolution 0.1 m) as makeOccupancyMap writes it: header lines 1–7 ("id" 4,
/// "size" 5, "res" 6, "data" 7), then 17 nodes (the root, 15 inner nodes, the leaf at depth 16):
/// 16 records of 2 bytes in a .bt, 17 of 5 bytes in a .ot.
std::string oneVoxel(const std::string& extension) {
  const std::string path = tempPath("cosmos_one_voxel" + extension);
  makeOccupancyMap({{Shape::sphere(0.01), at(0.05, 0.05, 0.05)}}, 0.1, path);
  return fileBytes(path);
}

std::size_t dataStart(const std::string& bytes) { return bytes.find("\ndata\n") + 6; }

/// `bytes` with its header line starting "KEY " replaced by `line` (dropped when empty).
std::string withHeaderLine(const std::string& bytes, const std::string& key,
                           const std::string& line) {
  const std::size_t begin = bytes.find("\n" + key + " ") + 1;
  const std::size_t end = bytes.find('\n', begin) + 1;
  return bytes.substr(0, begin) + (line.empty() ? "" : line + "\n") + bytes.substr(end);
}

/// `count` bytes of a fixed-seed generator (mt19937's output is specified, unlike distributions').
std::string randomBytes(std::size_t count) {
  std::mt19937 random(21);
  std::string bytes(count, '\0');
  for (char& c : bytes) c = static_cast<char>(random() & 0xffu);
  return bytes;
}

struct CorruptMap {
  const char* name;
  const char* extension;
  std::string bytes;
  std::string error;  ///< the message after "PATH"
};

std::vector<CorruptMap> corruptMaps() {
  const std::string bt = oneVoxel(".bt"), ot = oneVoxel(".ot");
  const std::string btHeader = bt.substr(0, dataStart(bt)), otHeader = ot.substr(0, dataStart(ot));
  const std::string corrupt = " (hint: the file may be truncated or corrupt)";
  const std::string range = " m is out of range (must be between 0.0001 and 1000 m)" + corrupt;
  std::string nanLogOdds = ot;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nanLogOdds.data() + dataStart(ot), &nan, sizeof nan);
  std::string tooDeep = withHeaderLine(btHeader, "size", "size 18");
  for (int k = 0; k < 16; ++k) tooDeep += std::string("\x03\x00", 2);  // child 0 inner, 16 deep
  return {
      {"empty", ".bt", "", ": map: the file is empty"},
      {"random", ".ot", randomBytes(300),
       ": map: not an OctoMap full (.ot) file: its first line does not start with '# Octomap "
       "OcTree file' (hint: a .bt file must be named .bt)"},
      {"header_only", ".bt", bt.substr(0, bt.find("data\n")),
       ": map: the header ends without a 'data' line" + corrupt},
      {"no_size", ".bt", withHeaderLine(bt, "size", ""),
       ":6: map: the header has no 'size' line before 'data'" + corrupt},
      {"bad_line", ".bt", withHeaderLine(bt, "id", "id OcTree 2"),
       ":4: map: not an OctoMap header line (expected '# comment', 'id TYPE', 'size NODES', "
       "'res METRES' or 'data')" +
           corrupt},
      {"res_tiny", ".bt", withHeaderLine(bt, "res", "res 1e-300"),
       ":6: map: resolution 1e-300" + range},
      {"res_huge", ".bt", withHeaderLine(bt, "res", "res 1e300"),
       ":6: map: resolution 1e+300" + range},
      {"res_nan", ".bt", withHeaderLine(bt, "res", "res nan"), ":6: map: resolution nan" + range},
      {"res_zero", ".bt", withHeaderLine(bt, "res", "res 0"), ":6: map: resolution 0" + range},
      {"res_negative", ".bt", withHeaderLine(bt, "res", "res -0.1"),
       ":6: map: resolution -0.1" + range},
      {"res_huge", ".ot", withHeaderLine(ot, "res", "res 1e300"),
       ":6: map: resolution 1e+300" + range},
      {"no_data", ".bt", btHeader,
       ": map: the data ends after 0 bytes, inside node record 1 (the header declares 17 nodes)" +
           corrupt},
      {"truncated", ".bt", bt.substr(0, dataStart(bt) + 3),
       ": map: the data ends after 3 bytes, inside node record 2 (the header declares 17 nodes)" +
           corrupt},
      {"truncated", ".ot", ot.substr(0, dataStart(ot) + 7),
       ": map: the data ends after 7 bytes, inside node record 2 (the header declares 17 nodes)" +
           corrupt},
      {"size_mismatch", ".bt", withHeaderLine(bt, "size", "size 16"),
       ": map: the data holds 17 nodes, the header (line 5) declares 16" + corrupt},
      {"trailing_bytes", ".bt", bt + "xy", ": map: 2 bytes follow the last node record" + corrupt},
      {"too_deep", ".bt", tooDeep,
       ": map: node record 16 goes deeper than OctoMap's 16 levels (the header declares 18 nodes)" +
           corrupt},
      {"nan_log_odds", ".ot", nanLogOdds,
       ": map: node record 1 has a non-finite log-odds (the header declares 17 nodes)" + corrupt},
      // liboctomap recursed on random node records until the stack ran out.
      {"random_records", ".bt", btHeader + randomBytes(3000),
       ": map: node record 16 goes deeper than OctoMap's 16 levels (the header declares 17 nodes)" +
           corrupt},
      {"random_records", ".ot", otHeader + randomBytes(3000),
       ": map: node record 17 goes deeper than OctoMap's 16 levels (the header declares 17 nodes)" +
           corrupt},
  };
}

TEST(LoadOccupancyMap, CorruptFilesAreRejectedBeforeOctoMapReadsThem) {
  for (const CorruptMap& c : corruptMaps()) {
    const std::string path = tempPath(std::string("cosmos_corrupt_") + c.name + c.extension);
    std::ofstream(path, std::ios::binary) << c.bytes;
    testing::internal::CaptureStderr();
    const std::string message = messageOf([&] { loadOccupancyMap(path, "map"); });
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << c.name << c.extension;
    EXPECT_EQ(message, path + c.error) << c.name << c.extension;
  }
}

// The committed room map, and a .ot, load to exactly the occupied leaves liboctomap's own reader
// finds, without a word on standard error.
TEST(LoadOccupancyMap, LeavesAreThoseOfOctoMapsOwnReader) {
  const std::string full = tempPath("cosmos_three_shapes.ot");
  makeOccupancyMap(threeShapes(), kResolution, full);
  for (const std::string& path :
       {std::string(COSMOS_WORLDS_DIR) + "/maps/room.bt", threeShapesMap(), full}) {
    testing::internal::CaptureStderr();
    const auto map = loadOccupancyMap(path);
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << path;
    std::vector<std::array<double, 4>> ours, octomaps;
    for (const OccupiedLeaf& leaf : occupiedLeafCubes(*map))
      ours.push_back({leaf.center.x(), leaf.center.y(), leaf.center.z(), leaf.edge});
    testing::internal::CaptureStderr();  // liboctomap's own reader reports what it reads
    for (const Leaf& leaf : occupiedLeaves(path, 0.5))
      octomaps.push_back({leaf.center.x(), leaf.center.y(), leaf.center.z(), 2.0 * leaf.half});
    testing::internal::GetCapturedStderr();
    std::sort(ours.begin(), ours.end());
    std::sort(octomaps.begin(), octomaps.end());
    EXPECT_EQ(ours, octomaps) << path;
    EXPECT_EQ(map->occupiedLeaves, static_cast<int>(octomaps.size())) << path;
  }
}

// The threshold decides what is occupied: in a .ot file, the probabilities survive; in a .bt they
// become occupied/free at 0.5.
TEST(LoadOccupancyMap, ThresholdSelectsTheOccupiedVoxels) {
  const std::vector<MapPrimitive> scene = {{kAlignedBox, kAlignedPose, 0.9},
                                           {Shape::box(0.08, 0.08, 0.08), at(-0.4, 0, 0.08), 0.6}};
  const std::string full = tempPath("cosmos_threshold.ot");
  const std::string binary = tempPath("cosmos_threshold.bt");
  makeOccupancyMap(scene, kResolution, full);
  makeOccupancyMap(scene, kResolution, binary);
  const Shape ball = Shape::sphere(0.05);
  const SE3 nearSecond = at(-0.4, 0.0, 0.3);  // 0.14 m above the second box, 0.72 m from the first
  OccupancyQuery query;
  ShapeDistance d;

  const auto both = loadOccupancyMap(full, "map", 0.5);
  ASSERT_TRUE(occupancyDistance(*both, SE3{}, ball, nearSecond, 10.0, query, d));
  EXPECT_NEAR(d.distance, 0.3 - 0.16 - 0.05, kDistanceTol);

  const auto strong = loadOccupancyMap(full, "map", 0.7);
  EXPECT_LT(strong->occupiedLeaves, both->occupiedLeaves);
  EXPECT_EQ(strong->occupiedLeaves, 24);  // the aligned box alone
  ASSERT_TRUE(occupancyDistance(*strong, SE3{}, ball, nearSecond, 10.0, query, d));
  const ShapeDistance closed = computeShapeDistance(ball, nearSecond, kAlignedBox, kAlignedPose);
  EXPECT_NEAR(d.distance, closed.distance, kDistanceTol);
  EXPECT_FALSE(occupancyDistance(*strong, SE3{}, ball, nearSecond, 0.5, query, d));

  EXPECT_EQ(messageOf([&] { loadOccupancyMap(full, "map", 0.95); }),
            full + ": map: no voxel is occupied at occupancy threshold 0.95 (" +
                std::to_string(both->occupiedLeaves) +
                " leaves) (hint: lower the threshold or check that the map is not empty)");

  // .bt: both boxes are stored occupied at OctoMap's clamping maximum (0.971).
  const auto binaryStrong = loadOccupancyMap(binary, "map", 0.7);
  EXPECT_EQ(binaryStrong->occupiedLeaves, both->occupiedLeaves);
}

// ---- The exact query ----------------------------------------------------------------------------

// The box of kAlignedBox rasterizes exactly, so the map distance is the primitive's closed form.
TEST(OccupancyDistance, MatchesTheClosedFormOfTheRasterizedBox) {
  const std::string path = tempPath("cosmos_aligned_only.bt");
  makeOccupancyMap({{kAlignedBox, kAlignedPose}}, kResolution, path);
  const auto map = loadOccupancyMap(path);
  struct Case {
    const char* name;
    Shape shape;
    SE3 pose;
    double distance;
  };
  const std::vector<Case> cases = {
      {"sphere_above", Shape::sphere(0.1), at(0.3, 0.01, 0.5), 0.16},
      {"sphere_corner", Shape::sphere(0.05), at(0.58, 0.18, 0.34), std::sqrt(3 * 0.01) - 0.05},
      {"capsule_along_side", Shape::capsule(0.03, 0.2), at(0.3, 0.2, 0.12), 0.09},
      {"capsule_tilted", Shape::capsule(0.03, 0.3), rotated(Vector3::UnitY(), 0.6, {0.3, 0, 0.45}),
       -1.0},
      {"cylinder_end_on", Shape::cylinder(0.05, 0.1), at(0.32, 0.0, 0.35), 0.06},
      {"box_face_on", Shape::box(0.05, 0.05, 0.05), at(0.6, 0.0, 0.1), 0.07},
      {"box_rotated", Shape::box(0.05, 0.03, 0.04),
       rotated(Vector3(1, 1, 0), 0.8, {0.3, -0.2, 0.3}), -1.0},
      {"cone_apex_down", Shape::cone(0.05, 0.1), rotated(Vector3::UnitX(), M_PI, {0.2, 0, 0.4}),
       0.11},
      {"sphere_penetrating", Shape::sphere(0.05), at(0.32, 0.0, 0.26), -0.03},
  };
  OccupancyQuery query;
  for (const Case& c : cases) {
    const ShapeDistance closed = exactToBox(c.shape, c.pose, kAlignedBox.size, kAlignedPose);
    if (c.distance != -1.0) {
      EXPECT_NEAR(closed.distance, c.distance, kPenetrationTol) << c.name << " (hand value)";
    }
    ShapeDistance d;
    ASSERT_TRUE(occupancyDistance(*map, SE3{}, c.shape, c.pose, 1.0, query, d)) << c.name;
    const double tol = closed.distance < 0 ? kPenetrationTol : kDistanceTol;
    EXPECT_NEAR(d.distance, closed.distance, tol) << c.name;
    if (closed.distance > 0.0) {
      EXPECT_NEAR((d.pointOnA - d.pointOnB).norm(), d.distance, kDistanceTol) << c.name;
      EXPECT_LT((d.normal - (d.pointOnA - d.pointOnB) / d.distance).norm(), 1e-6) << c.name;
      // Each point on its own solid: B on the box's surface, A at the distance from it.
      const Vector3 pB = kAlignedPose.actInvPoint(d.pointOnB);
      EXPECT_NEAR((pB.cwiseAbs() - kAlignedBox.size).maxCoeff(), 0.0, 1e-6) << c.name;
      const SE3 atPointOnA{Matrix3::Identity(), d.pointOnA};
      EXPECT_NEAR(
          computeShapeDistance(Shape::sphere(1e-9), atPointOnA, kAlignedBox, kAlignedPose).distance,
          d.distance, 1e-4)
          << c.name;
    }
    EXPECT_NEAR(d.normal.norm(), 1.0, 1e-12) << c.name;
    EXPECT_LE(query.exactQueries, 40) << c.name;  // the bound opens few of the 24 cubes
  }
}

struct RandomCase {
  Shape shape;
  SE3 pose;
};

std::vector<RandomCase> randomCases(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), size(0.02, 0.12);
  // Each draw a statement of its own, in the order GCC evaluated the arguments (last first): the
  // order of a call's arguments is unspecified, and clang drew other cases from the seed.
  auto draw3 = [&](auto& d) {
    const double z = d(rng), y = d(rng), x = d(rng);
    return Vector3(x, y, z);
  };
  std::vector<RandomCase> cases;
  for (int k = 0; k < count; ++k) {
    Shape shape;
    const double a = size(rng);  // the last size argument
    switch (k % 5) {
      case 0:
        shape = Shape::sphere(a);
        break;
      case 1:
        shape = Shape::capsule(size(rng), 2.0 * a);
        break;
      case 2: {
        const double y = size(rng), x = size(rng);
        shape = Shape::box(x, y, a);
        break;
      }
      case 3:
        shape = Shape::cylinder(size(rng), 2.0 * a);
        break;
      default:
        shape = Shape::cone(size(rng), 2.0 * a);
        break;
    }
    const Vector3 axis = draw3(u);
    const Vector3 p = draw3(u).cwiseProduct(Vector3(0.6, 0.6, 0.4)) + Vector3(0.0, 0.1, 0.25);
    cases.push_back({shape, rotated(axis, 3.0 * u(rng), p)});
  }
  return cases;
}

// Random spheres, capsules, boxes, cylinders and cones around the three shapes, the map placed
// at the identity and at a rotated pose: the query equals the minimum over every occupied leaf.
TEST(OccupancyDistance, EqualsBruteForceOverAllLeaves) {
  const auto map = loadOccupancyMap(threeShapesMap());
  const std::vector<Leaf> leaves = occupiedLeaves(threeShapesMap(), 0.5);
  ASSERT_EQ(static_cast<int>(leaves.size()), map->occupiedLeaves);
  const double rho0 = 0.25;
  OccupancyQuery query;
  int within = 0, penetrating = 0, exact = 0;
  for (const SE3& X_WM : {SE3{}, rotated(Vector3(1, -2, 0.5), 0.9, {0.3, -0.2, 0.1})}) {
    for (const RandomCase& c : randomCases(150, 11)) {
      const SE3 X_WS = X_WM * c.pose;
      const ShapeDistance brute = bruteForce(leaves, X_WM, c.shape, X_WS);
      ShapeDistance d;
      const bool found = occupancyDistance(*map, X_WM, c.shape, X_WS, rho0, query, d);
      exact += query.exactQueries;
      if (std::abs(brute.distance - rho0) < kDistanceTol) continue;  // at the cut
      ASSERT_EQ(found, brute.distance < rho0)
          << shapeTypeName(c.shape.type) << " brute " << brute.distance;
      if (!found) continue;
      ++within;
      const double tol = brute.distance < 0 ? kPenetrationTol : kDistanceTol;
      penetrating += brute.distance < 0;
      EXPECT_NEAR(d.distance, brute.distance, tol) << shapeTypeName(c.shape.type);
      EXPECT_NEAR(d.normal.norm(), 1.0, 1e-9);
      if (d.distance > 0) {
        EXPECT_NEAR((d.pointOnA - d.pointOnB).norm(), d.distance, kDistanceTol);
      }
    }
  }
  EXPECT_GT(within, 100);  // the cases do reach the map
  EXPECT_GT(penetrating, 5);
  RecordProperty("exact_queries_per_case", std::to_string(exact / 300.0));
}

// The narrow phase itself, on a map whose voxels fill a box exactly: capsules against the exact
// segment–box distance, cylinders against a dense sampling of their surface (an upper bound
// within one sample spacing of exact). libccd's GJK, which FCL's distance() uses, fails these
// (LibccdGjk below).
TEST(OccupancyDistance, NarrowPhaseIsExact) {
  const std::string path = tempPath("cosmos_aligned_only.bt");
  makeOccupancyMap({{kAlignedBox, kAlignedPose}}, kResolution, path);
  const auto map = loadOccupancyMap(path);
  OccupancyQuery query;
  ShapeDistance d;
  int capsules = 0, cylinders = 0;
  for (const RandomCase& c : randomCases(400, 29)) {
    if (c.shape.type != ShapeType::Capsule && c.shape.type != ShapeType::Cylinder) continue;
    const SE3 X_BS = kAlignedPose.inverse() * c.pose;
    if (c.shape.type == ShapeType::Capsule) {
      const double exact = capsuleToBox(c.shape, X_BS, kAlignedBox.size);
      if (exact <= 1e-3) continue;
      ASSERT_TRUE(occupancyDistance(*map, SE3{}, c.shape, c.pose, 10.0, query, d));
      EXPECT_NEAR(d.distance, exact, 1e-9);
      ++capsules;
    } else {
      double spacing = 0.0;
      const double sampled = cylinderToBoxSampled(c.shape, X_BS, kAlignedBox.size, 300, spacing);
      if (sampled <= spacing) continue;
      ASSERT_TRUE(occupancyDistance(*map, SE3{}, c.shape, c.pose, 10.0, query, d));
      EXPECT_LE(d.distance, sampled + 1e-9);
      EXPECT_GE(d.distance, sampled - spacing);
      ++cylinders;
    }
  }
  EXPECT_GT(capsules, 40);
  EXPECT_GT(cylinders, 40);
}

// computeShapeDistance (GJK on the cores, collision/gjk.hpp) for capsule–box against the exact
// segment–box distance: exact to rounding, as FCL's own GJK (GST_INDEP) is. (libccd's GJK, which
// FCL's distance() uses by default, is off by up to 5.9e-3 m over 20 000 such cases.)
TEST(CoreGjk, CapsuleBoxDistanceIsExact) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worstCore = 0.0, worstIndep = 0.0;
  int cases = 0;
  for (int k = 0; k < 2000; ++k) {
    const Shape capsule = Shape::capsule(0.02 + 0.05 * (1 + u(rng)), 0.05 + 0.2 * (1 + u(rng)));
    const Vector3 half = Vector3::Constant(0.01 * (1 << (k % 4)));
    const Vector3 axis(u(rng), u(rng), u(rng));
    const SE3 X = rotated(axis, 3.0 * u(rng), {0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng)});
    const double exact = capsuleToBox(capsule, X, half);
    if (exact <= 1e-3) continue;
    ++cases;
    const double core =
        computeShapeDistance(capsule, X, Shape::box(half.x(), half.y(), half.z()), SE3{}).distance;
    const double indep = exactToBox(capsule, X, half, SE3{}).distance;
    worstCore = std::max(worstCore, std::abs(core - exact));
    worstIndep = std::max(worstIndep, std::abs(indep - exact));
  }
  EXPECT_GT(cases, 1500);
  EXPECT_LT(worstCore, 1e-12);
  EXPECT_LT(worstIndep, 1e-9);
}

TEST(OccupancyDistance, NothingWithinRho0AndUnsupportedShapes) {
  const auto map = loadOccupancyMap(threeShapesMap());
  OccupancyQuery query;
  ShapeDistance d;
  d.distance = 42.0;
  EXPECT_FALSE(occupancyDistance(*map, SE3{}, Shape::sphere(0.1), at(3, 0, 0), 0.1, query, d));
  EXPECT_EQ(d.distance, 42.0);        // untouched
  EXPECT_LE(query.nodesVisited, 64);  // culled on the way down, far from the leaves
  EXPECT_EQ(query.exactQueries, 0);
  EXPECT_THROW(occupancyDistance(*map, SE3{}, Shape::halfSpace(), SE3{}, 0.1, query, d),
               std::invalid_argument);
  EXPECT_THROW(occupancyDistance(*map, SE3{}, Shape::occupancyMap(map), SE3{}, 0.1, query, d),
               std::invalid_argument);
}

// Apart from the map the query touches no heap; in contact FCL's EPA allocates its polytope.
TEST(OccupancyDistance, AllocatesNothingApart) {
  const auto map = loadOccupancyMap(threeShapesMap());
  OccupancyQuery query;
  ShapeDistance d;
  std::vector<RandomCase> apart;
  for (const RandomCase& c : randomCases(100, 3))
    if (!occupancyDistance(*map, SE3{}, c.shape, c.pose, 0.25, query, d) || d.distance > 0.0)
      apart.push_back(c);
  ASSERT_GT(apart.size(), 50u);
  int found = 0;
  const long allocations = test::allocationsDuring([&] {
    for (const RandomCase& c : apart)
      found += occupancyDistance(*map, SE3{}, c.shape, c.pose, 0.25, query, d);
  });
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(found, 30);
}

// ---- computeProximity with a map obstacle -------------------------------------------------------

TEST(OccupancyProximity, PumaInAMapMatchesTheQueryAndIsCulledWhenFar) {
  const std::string urdf = std::string(COSMOS_ROBOTS_DIR) + "/puma560.urdf";
  const Model model = loadUrdf(urdf);
  Data data(model);
  VectorX q(model.nq);
  q << 0.3, 0.6, -0.4, 0.2, 0.5, 0.0;
  forwardKinematics(model, data, q);
  // A wall and a box in front of the arm.
  const std::string path = tempPath("cosmos_puma_wall.bt");
  makeOccupancyMap({{Shape::box(0.1, 1.0, 0.8), at(0.95, 0, 0.8)},
                    {Shape::box(0.15, 0.15, 0.15), at(0.55, -0.35, 0.5)}},
                   kResolution, path);
  const auto map = loadOccupancyMap(path, "obstacle 'wall'");
  const std::vector<Leaf> leaves = occupiedLeaves(path, 0.5);

  CollisionModel world = loadCollisionModel(model, urdf);
  const int wall = world.addObstacle("wall", Shape::occupancyMap(map), SE3{});
  CollisionData cdata(world);
  const double rho0 = 0.4;
  computeProximity(world, cdata, data, rho0);
  int fromMap = 0;
  for (int k = 0; k < cdata.count; ++k) {
    const Proximity& p = cdata.proximities[k];
    if (p.obstacle < 0) continue;  // a self pair
    ASSERT_EQ(p.obstacle, wall);
    const LinkGeometry& g = world.geometries[p.geometry];
    const ShapeDistance brute = bruteForce(leaves, SE3{}, g.shape, cdata.oMg[p.geometry]);
    EXPECT_NEAR(p.distance, brute.distance, kDistanceTol) << g.name;
    EXPECT_LT(p.distance, rho0);
    ++fromMap;
  }
  EXPECT_GE(fromMap, 3);
  // Every geometry the query left out is farther than ρ0, or fixed to the world (the base: an
  // invariant pair, never queried).
  for (std::size_t g = 0; g < world.geometries.size(); ++g) {
    bool reported = false;
    for (int k = 0; k < cdata.count; ++k)
      reported |= cdata.proximities[k].obstacle == wall && cdata.proximities[k].geometry == int(g);
    if (!reported && !world.invariantPair(static_cast<int>(g), wall)) {
      EXPECT_GE(bruteForce(leaves, SE3{}, world.geometries[g].shape, cdata.oMg[g]).distance,
                rho0 - kDistanceTol)
          << world.geometries[g].name;
    }
  }
  // The map pairs add no allocation to those of the self pairs (FCL's GJK allocates its support
  // objects per call there).
  const CollisionModel selfOnly = loadCollisionModel(model, urdf);
  CollisionData selfData(selfOnly);
  computeProximity(selfOnly, selfData, data, rho0);
  EXPECT_EQ(test::allocationsDuring([&] { computeProximity(world, cdata, data, rho0); }),
            test::allocationsDuring([&] { computeProximity(selfOnly, selfData, data, rho0); }));

  // The same map 10 m away: culled by its bounds before the narrow phase.
  CollisionModel far = loadCollisionModel(model, urdf);
  far.addObstacle("wall", Shape::occupancyMap(map), at(10, 0, 0));
  CollisionData farData(far);
  computeProximity(far, farData, data, rho0);
  EXPECT_EQ(farData.narrowPhaseCount, selfData.narrowPhaseCount);
  EXPECT_EQ(farData.count, selfData.count);
}

// ---- The distance field -------------------------------------------------------------------------

// The field knows, per voxel, the occupied voxel nearest that voxel's centre, so a point's field
// distance is off by at most the two half diagonals (√3 · resolution); a sampled surface adds at
// most the gap between samples. Never nearer than exact beyond GJK's tolerance: every field
// distance is to a real occupied voxel from a real point of the shape.
TEST(OccupancyEdt, DistancesWithinTheVoxelAndSamplingBound) {
  const auto map = loadOccupancyMap(threeShapesMap());
  const OccupancyEdt edt =
      makeOccupancyEdt(*map, Vector3(-1, -1, -0.5), Vector3(1, 1, 1), /*maxDistance=*/0.5);
  OccupancyQuery query;
  const double spacing = kResolution;
  std::map<std::string, double> worst;
  int compared = 0;
  for (const RandomCase& c : randomCases(300, 23)) {
    if (c.shape.type == ShapeType::Cone) continue;
    const EdtSamples samples = makeEdtSamples(c.shape, spacing);
    ShapeDistance exact, field;
    if (!occupancyDistance(*map, SE3{}, c.shape, c.pose, 0.3, query, exact) || exact.distance <= 0)
      continue;
    ASSERT_TRUE(edtDistance(edt, SE3{}, samples, c.pose, 0.5, field));
    const std::string name = shapeTypeName(c.shape.type);
    EXPECT_GE(field.distance, exact.distance - kDistanceTol) << name;
    worst[name] = std::max(worst[name], field.distance - exact.distance);
    EXPECT_NEAR(field.normal.norm(), 1.0, 1e-9);
    ++compared;
  }
  EXPECT_GT(compared, 100);
  const double voxel = std::sqrt(3.0) * kResolution;
  EXPECT_LE(worst["sphere"], voxel);
  EXPECT_LE(worst["capsule"], voxel + spacing / 2);
  EXPECT_LE(worst["cylinder"], voxel + spacing);
  EXPECT_LE(worst["box"], voxel + spacing);
  for (const auto& [name, w] : worst) RecordProperty("edt_worst_error_" + name, std::to_string(w));
  EXPECT_THROW(makeEdtSamples(Shape::halfSpace(), spacing), std::invalid_argument);
}

// ---- FCL's own OcTree distance ------------------------------------------------------------------

// FCL 0.7's shape–OcTree distance (the path with issues #466, #504, #639, #640) against the same
// brute force, on the pairs tried here: 100 random shapes (17–19 of each type) apart from the
// three-shape map, shape first, with each GJK solver. Found, and recorded in collision/README.md:
//  - the nearest points come back in the wrong order for every pair and both solvers (#504):
//    nearest_points[0] is on the map, [1] on the shape;
//  - with GST_INDEP every distance agrees to 1e-5 m: the octree traversal itself is right here;
//  - with GST_LIBCCD (FCL's default) sphere, box, capsule and cone agree to 2e-6 m, but a cylinder
//    distance is 3.6e-4 m too large (0.286603 for 0.286245, the closed-form distance from the
//    nearest voxel's corner): libccd's GJK, the same error as for a plain cylinder–box pair.
// A test failing here means FCL changed: re-check before relying on its OcTree path.
TEST(FclOcTreeDistance, AgainstBruteForce) {
  auto tree = std::make_shared<octomap::OcTree>(0.1);
  testing::internal::CaptureStderr();
  ASSERT_TRUE(tree->readBinary(threeShapesMap()));
  testing::internal::GetCapturedStderr();
  const std::vector<Leaf> leaves = occupiedLeaves(threeShapesMap(), 0.5);
  fcl::CollisionObjectd octree(std::make_shared<fcl::OcTreed>(tree), fcl::Transform3d::Identity());
  std::map<std::string, double> worstLibccd, worstIndep;
  int cases = 0;
  for (const RandomCase& c : randomCases(100, 17)) {
    const ShapeDistance brute = bruteForce(leaves, SE3{}, c.shape, c.pose);
    if (brute.distance <= 0.0) continue;
    const Vector3& s = c.shape.size;
    std::shared_ptr<fcl::CollisionGeometryd> geometry;
    switch (c.shape.type) {
      case ShapeType::Sphere:
        geometry = std::make_shared<fcl::Sphered>(s.x());
        break;
      case ShapeType::Box:
        geometry = std::make_shared<fcl::Boxd>(2 * s);
        break;
      case ShapeType::Capsule:
        geometry = std::make_shared<fcl::Capsuled>(s.x(), s.z());
        break;
      case ShapeType::Cylinder:
        geometry = std::make_shared<fcl::Cylinderd>(s.x(), s.z());
        break;
      default:
        geometry = std::make_shared<fcl::Coned>(s.x(), s.z());
        break;
    }
    const fcl::CollisionObjectd shape(geometry, placement(c.pose));
    ++cases;
    const std::string name = shapeTypeName(c.shape.type);
    for (const fcl::GJKSolverType solver : {fcl::GST_LIBCCD, fcl::GST_INDEP}) {
      fcl::DistanceRequestd request(true);
      request.gjk_solver_type = solver;
      fcl::DistanceResultd result;
      fcl::distance(&shape, &octree, request, result);
      const double error = result.min_distance - brute.distance;
      EXPECT_GE(error, -kDistanceTol) << name;  // FCL's points are real points
      double& worst = (solver == fcl::GST_LIBCCD ? worstLibccd : worstIndep)[name];
      worst = std::max(worst, error);
      // Reversed (#504): the first point is on the map, the second at the distance from it.
      EXPECT_LT(distanceToLeaves(leaves, result.nearest_points[0]), 1e-9) << name;
      EXPECT_NEAR(distanceToLeaves(leaves, result.nearest_points[1]), result.min_distance,
                  kDistanceTol)
          << name;
    }
  }
  EXPECT_GT(cases, 80);
  for (const char* name : {"sphere", "box", "capsule", "cone", "cylinder"})
    EXPECT_LT(worstIndep[name], kDistanceTol) << name;
  for (const char* name : {"sphere", "box", "capsule", "cone"})
    EXPECT_LT(worstLibccd[name], 2e-6) << name;
  EXPECT_GT(worstLibccd["cylinder"], 3e-4);  // the wrong cylinder distance is still there
  EXPECT_LT(worstLibccd["cylinder"], 4e-4);
}

}  // namespace
}  // namespace cosmos
