// OctoMap occupancy maps: loading, the branch-and-bound distance query over the occupied octree
// (bound in collision/occupancy_map.hpp), the dynamicEDT3D field, and rasterizing primitives.
//
// Closest point of a convex primitive to a point p of its frame (for the bound and, through
// "inside", for rasterizing): sphere r p/|p|; box the clamp of p to the half extents; capsule the
// segment point clamp(p_z) pushed out by r; cylinder the radial part clamped to r and the axial
// part to ±L/2; cone the nearer projection, in the half-plane of the axis through p, onto the
// slant edge (apex–rim) and the base edge (base centre–rim).
#include "collision/occupancy_map.hpp"

#include <dynamicEDT3D/dynamicEDTOctomap.h>
#include <octomap/OcTree.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <unordered_set>

#include "collision/fcl_bridge.hpp"
#include "collision/gjk.hpp"
#include "core/error.hpp"

namespace cosmos {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Cubes whose bound is within this of the best distance are not opened: FCL's narrow phase is
// itself good to about 1e-6 m, so ties (a link face-on to a wall of voxels) cost no extra calls.
constexpr double kTieTolerance = 1e-6;  // [m]
constexpr int kLevels = 17;  // OctoMap's 16-level tree: cube edge = resolution · 2^level

/// The first line of an OctoMap file: binary (.bt, occupied/free) or full (.ot).
std::string firstHeaderLine(bool binary) {
  return binary ? "# Octomap OcTree binary file" : "# Octomap OcTree file";
}

}  // namespace

namespace detail {

bool closestPoint(const Shape& shape, const Vector3& p, Vector3& s) {
  const Vector3& size = shape.size;
  const double r = size.x();
  const double halfLength = 0.5 * size.z();
  switch (shape.type) {
    case ShapeType::Sphere: {
      const double norm = p.norm();
      if (norm <= r) return false;
      s = (r / norm) * p;
      return true;
    }
    case ShapeType::Box:
      s = p.cwiseMax(-size).cwiseMin(size);
      return s != p;
    case ShapeType::Capsule: {
      const Vector3 q(0.0, 0.0, std::clamp(p.z(), -halfLength, halfLength));
      const double norm = (p - q).norm();
      if (norm <= r) return false;
      s = q + (r / norm) * (p - q);
      return true;
    }
    case ShapeType::Cylinder: {
      const double rho = std::sqrt(p.x() * p.x() + p.y() * p.y());
      if (rho <= r && std::abs(p.z()) <= halfLength) return false;
      const double scale = rho > r ? r / rho : 1.0;
      s = {scale * p.x(), scale * p.y(), std::clamp(p.z(), -halfLength, halfLength)};
      return true;
    }
    case ShapeType::Cone: {
      const double rho = std::sqrt(p.x() * p.x() + p.y() * p.y());
      const double z = p.z();
      if (std::abs(z) <= halfLength && rho <= r * (halfLength - z) / size.z()) return false;
      // In the half-plane (ρ, z): slant edge apex (0, L/2) – rim (r, −L/2), base edge
      // (0, −L/2) – rim.
      const Eigen::Vector2d q(rho, z), apex(0.0, halfLength), rim(r, -halfLength);
      const Eigen::Vector2d edge = rim - apex;
      const double t = std::clamp((q - apex).dot(edge) / edge.squaredNorm(), 0.0, 1.0);
      Eigen::Vector2d best = apex + t * edge;
      const Eigen::Vector2d onBase(std::clamp(rho, 0.0, r), -halfLength);
      if ((q - onBase).squaredNorm() < (q - best).squaredNorm()) best = onBase;
      const double scale = rho > 0.0 ? best.x() / rho : 0.0;
      s = {scale * p.x(), scale * p.y(), best.y()};
      if (rho == 0.0) s.x() = best.x();
      return true;
    }
    case ShapeType::HalfSpace:
    case ShapeType::Mesh:
    case ShapeType::ConvexMesh:
    case ShapeType::OccupancyMap:
      break;
  }
  throw std::invalid_argument(std::string("closestPoint: unsupported shape ") +
                              shapeTypeName(shape.type));
}

}  // namespace detail

namespace {

using detail::closestPoint;

/// Lower bound on the distance from the shape at X_MS to the cube (centre c, half edge h) of the
/// map frame, −∞ when the cube may touch it (header: d ≥ n·(c − s) − h ‖n‖₁).
double lowerBound(const Shape& shape, const SE3& X_MS, const Vector3& c, double h) {
  const Vector3 p = X_MS.actInvPoint(c);
  Vector3 s;
  if (!closestPoint(shape, p, s)) return -kInfinity;
  // With v = p − s, d = |v| and n = R v / d: n·(c − s) = d and h ‖n‖₁ = h ‖R v‖₁ / d.
  const Vector3 v = p - s;
  const double d = v.norm();
  const double bound = d - h * (X_MS.R * v).lpNorm<1>() / d;
  return bound > 0.0 ? bound : -kInfinity;
}

/// The bound one alternating projection further, for a cube about to reach the narrow phase:
/// q = the cube's point nearest s (s nearest c as above), s' = the shape's point nearest q,
/// n' = (q − s') / |q − s'|, bound n'·(c − s') − h ‖n'‖₁; the larger of the two bounds. It is
/// exact for a cube under a flat face even when the cube's centre is beyond the face's edge.
double refinedBound(const Shape& shape, const SE3& X_MS, const Vector3& c, double h, double bound) {
  Vector3 s, s2;
  if (!closestPoint(shape, X_MS.actInvPoint(c), s)) return bound;
  const Vector3 q =
      X_MS.actPoint(s).cwiseMax(c - Vector3::Constant(h)).cwiseMin(c + Vector3::Constant(h));
  const Vector3 pq = X_MS.actInvPoint(q);
  if (!closestPoint(shape, pq, s2)) return bound;
  const Vector3 w = X_MS.R * (pq - s2);  // n' |q − s'|
  return std::max(bound, (w.dot(c - X_MS.actPoint(s2)) - h * w.lpNorm<1>()) / w.norm());
}

}  // namespace

// ---- The map -----------------------------------------------------------------------------------

/// A cube of the occupied octree: an occupied leaf, or an inner cube with an occupied leaf below.
struct MapNode {
  Vector3 center;      ///< map frame [m]
  double half = 0.0;   ///< half edge [m]
  int level = 0;       ///< edge = resolution · 2^level
  int firstChild = 0;  ///< children are nodes[firstChild, firstChild + childCount)
  int childCount = 0;  ///< 0 for an occupied leaf
};

struct OccupancyMap::Impl {
  std::vector<MapNode> nodes;  ///< nodes[0] is the root; children contiguous
  std::unique_ptr<octomap::OcTree> tree;
};

OccupancyMap::OccupancyMap() = default;
OccupancyMap::~OccupancyMap() = default;
OccupancyMap::OccupancyMap(OccupancyMap&&) noexcept = default;
OccupancyMap& OccupancyMap::operator=(OccupancyMap&&) noexcept = default;

namespace {

/// Marks in `live` every node whose subtree holds an occupied leaf; returns whether `node`'s does.
bool markOccupied(const octomap::OcTree& tree, const octomap::OcTreeNode* node,
                  std::unordered_set<const octomap::OcTreeNode*>& live) {
  bool any = false;
  if (!tree.nodeHasChildren(node)) {
    any = tree.isNodeOccupied(node);
  } else {
    for (unsigned i = 0; i < 8; ++i)
      if (tree.nodeChildExists(node, i) && markOccupied(tree, tree.getNodeChild(node, i), live))
        any = true;
  }
  if (any) live.insert(node);
  return any;
}

/// The occupied part of `tree`, breadth first, children contiguous.
std::vector<MapNode> flattenOccupied(const octomap::OcTree& tree) {
  std::unordered_set<const octomap::OcTreeNode*> live;
  const octomap::OcTreeNode* root = tree.getRoot();
  if (!root || !markOccupied(tree, root, live)) return {};
  struct Pending {
    const octomap::OcTreeNode* node;
    octomap::OcTreeKey key;
    unsigned depth;
  };
  const unsigned maxDepth = tree.getTreeDepth();
  const auto center = [&](const octomap::OcTreeKey& key, unsigned depth) {
    return Vector3(tree.keyToCoord(key[0], depth), tree.keyToCoord(key[1], depth),
                   tree.keyToCoord(key[2], depth));
  };
  const auto tree_max_val = static_cast<octomap::key_type>(1u << (maxDepth - 1));
  const octomap::OcTreeKey rootKey(tree_max_val, tree_max_val, tree_max_val);
  std::vector<MapNode> nodes;
  nodes.reserve(live.size());
  std::vector<Pending> queue;
  queue.reserve(live.size());
  nodes.push_back({center(rootKey, 0), 0.5 * tree.getNodeSize(0), static_cast<int>(maxDepth)});
  queue.push_back({root, rootKey, 0});
  for (std::size_t k = 0; k < queue.size(); ++k) {
    const Pending item = queue[k];
    if (!tree.nodeHasChildren(item.node)) continue;  // an occupied leaf
    const int first = static_cast<int>(nodes.size());
    const auto offset = static_cast<octomap::key_type>(tree_max_val >> (item.depth + 1));
    for (unsigned i = 0; i < 8; ++i) {
      if (!tree.nodeChildExists(item.node, i)) continue;
      const octomap::OcTreeNode* child = tree.getNodeChild(item.node, i);
      if (live.count(child) == 0) continue;
      octomap::OcTreeKey key;
      octomap::computeChildKey(i, offset, item.key, key);
      const unsigned depth = item.depth + 1;
      nodes.push_back(
          {center(key, depth), 0.5 * tree.getNodeSize(depth), static_cast<int>(maxDepth - depth)});
      queue.push_back({child, key, depth});
    }
    nodes[k].firstChild = first;
    nodes[k].childCount = static_cast<int>(nodes.size()) - first;
  }
  return nodes;
}

std::string extensionOf(const std::string& path) {
  return std::filesystem::path(path).extension().string();
}

// Voxel edges a map may have [m]. Finer than 0.1 mm is below any depth sensor and leaves OctoMap's
// 2^16 voxels per axis less than 6.6 m of room; coarser than 1 km makes one voxel larger than any
// arm's workspace. Outside, the file is corrupt (1e-300, 1e300 …), not a map.
constexpr double kMinResolution = 1e-4;  // [m]
constexpr double kMaxResolution = 1e3;   // [m]

void checkResolution(double resolution, const std::string& path, int line,
                     const std::string& element, const std::string& hint) {
  if (resolution >= kMinResolution && resolution <= kMaxResolution) return;  // false for NaN
  std::ostringstream reason;
  reason << "resolution " << resolution << " m is out of range (must be between " << kMinResolution
         << " and " << kMaxResolution << " m)";
  throw LoadError(path, line, element, reason.str(), hint);
}

/// The header of an OctoMap file as liboctomap writes it (AbstractOcTree::write,
/// AbstractOccupancyOcTree::writeBinaryConst): the first line, then lines "# comment", "id TYPE",
/// "size NODES", "res METRES" and "data", after which the node records start.
struct MapHeader {
  std::string id;
  unsigned long long size = 0;  ///< nodes of the tree (leaves and inner nodes)
  double resolution = 0.0;      ///< [m]
  int sizeLine = 0;
  std::size_t dataStart = 0;  ///< byte offset of the first node record
};

/// Parses the header of `bytes`, whose first line has been checked; LoadError naming the line.
MapHeader parseHeader(const std::string& bytes, const std::string& path,
                      const std::string& element) {
  const std::string corrupt = "the file may be truncated or corrupt";
  MapHeader header;
  int idLine = 0, resLine = 0;
  std::size_t at = bytes.find('\n');
  for (int line = 2; at != std::string::npos; ++line) {
    const std::size_t begin = at + 1;
    at = bytes.find('\n', begin);
    std::istringstream fields(bytes.substr(begin, at == std::string::npos ? at : at - begin));
    std::string key, value, extra;
    fields >> key >> value >> extra;
    if (key.empty() || key[0] == '#') continue;
    if (key == "data" && value.empty()) {
      if (idLine == 0 || header.sizeLine == 0 || resLine == 0)
        throw LoadError(path, line, element,
                        std::string("the header has no '") +
                            (idLine == 0            ? "id"
                             : header.sizeLine == 0 ? "size"
                                                    : "res") +
                            "' line before 'data'",
                        corrupt);
      if (header.id != "OcTree")
        throw LoadError(path, idLine, element,
                        "tree type '" + header.id + "' is not supported (supported: OcTree)",
                        "convert it to a plain occupancy OcTree");
      header.dataStart = at == std::string::npos ? bytes.size() : at + 1;
      return header;
    }
    const char* first = value.data();
    const char* last = first + value.size();
    if (key == "id" && !value.empty() && extra.empty()) {
      header.id = value;
      idLine = line;
    } else if (key == "size" && !value.empty() && extra.empty() &&
               std::from_chars(first, last, header.size).ptr == last) {
      header.sizeLine = line;
    } else if (key == "res" && !value.empty() && extra.empty() &&
               std::from_chars(first, last, header.resolution).ptr == last) {
      checkResolution(header.resolution, path, line, element, corrupt);
      resLine = line;
    } else {
      throw LoadError(path, line, element,
                      "not an OctoMap header line (expected '# comment', 'id TYPE', 'size NODES', "
                      "'res METRES' or 'data')",
                      corrupt);
    }
  }
  throw LoadError(path, 0, element, "the header ends without a 'data' line", corrupt);
}

constexpr unsigned kTreeDepth = kLevels - 1;  // OctoMap's: leaves at depth ≤ 16

/// Walks the node records of a data section the way liboctomap reads them, building nothing, so
/// that liboctomap (which trusts them: it recurses without a depth limit and reads on past the end)
/// only ever sees a well-formed tree. Binary (.bt, OccupancyOcTreeBase::readBinaryNode): a record
/// of two bytes per inner node, two bits per child (0 none, 1 free leaf, 2 occupied leaf, 3 inner
/// node, whose record follows in child order). Full (.ot, OcTreeBaseImpl::readNodesRecurs): a
/// record per node, its float log-odds and a byte of child bits, the children's records following.
struct RecordWalk {
  std::string_view data;
  bool binary = true;
  std::size_t at = 0;            ///< bytes read
  int records = 0;               ///< records read
  unsigned long long nodes = 0;  ///< nodes read (a .bt's leaves have no record)
  std::string problem;           ///< why the walk stopped, "" when it did not

  /// Reads the record of a node at `depth` and its subtree's; false on a problem.
  bool record(unsigned depth) {
    const std::size_t length = binary ? 2 : sizeof(float) + 1;
    ++records;
    if (data.size() - at < length) {
      problem = "the data ends after " + std::to_string(data.size()) +
                " bytes, inside node record " + std::to_string(records);
      return false;
    }
    if (!binary) {
      float logOdds = 0.0f;
      std::memcpy(&logOdds, data.data() + at, sizeof logOdds);
      if (!std::isfinite(logOdds)) {
        problem = "node record " + std::to_string(records) + " has a non-finite log-odds";
        return false;
      }
    }
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(data[at + k]); };
    const unsigned bits = binary ? byte(0) | byte(1) << 8 : byte(sizeof(float));
    at += length;
    nodes += binary ? 0 : 1;  // this node; a .bt's nodes are counted at their parent's record
    for (unsigned child = 0; child < 8; ++child) {
      const unsigned code = binary ? (bits >> (2 * child)) & 3u : (bits >> child) & 1u;
      if (binary && code != 0) ++nodes;
      if (code != (binary ? 3u : 1u)) continue;
      // The child's depth is at most kTreeDepth; in a .bt its record describes nodes one deeper.
      if (depth + (binary ? 2 : 1) > kTreeDepth) {
        problem = "node record " + std::to_string(records) + " goes deeper than OctoMap's " +
                  std::to_string(kTreeDepth) + " levels";
        return false;
      }
      if (!record(depth + 1)) return false;
    }
    return true;
  }
};

/// Checks the node records of `header`'s data section against its declared size (RecordWalk).
void checkRecords(const std::string& bytes, const MapHeader& header, bool binary,
                  const std::string& path, const std::string& element) {
  RecordWalk walk;
  walk.data = std::string_view(bytes).substr(header.dataStart);
  walk.binary = binary;
  if (header.size > 0) {
    walk.nodes = binary ? 1 : 0;  // a .bt's root, which no parent record counts
    walk.record(0);
  }
  std::ostringstream reason;
  if (!walk.problem.empty())
    reason << walk.problem << " (the header declares " << header.size << " nodes)";
  else if (walk.nodes != header.size)
    reason << "the data holds " << walk.nodes << " nodes, the header (line " << header.sizeLine
           << ") declares " << header.size;
  else if (walk.at != walk.data.size())
    reason << walk.data.size() - walk.at << " bytes follow the last node record";
  else
    return;
  throw LoadError(path, 0, element, reason.str(), "the file may be truncated or corrupt");
}

}  // namespace

std::shared_ptr<const OccupancyMap> loadOccupancyMap(const std::string& path,
                                                     const std::string& element,
                                                     double occupancyThreshold) {
  if (!(occupancyThreshold > 0.0 && occupancyThreshold < 1.0)) {
    std::ostringstream reason;
    reason << "occupancy threshold is " << occupancyThreshold << " (must be between 0 and 1)";
    throw LoadError(path, 0, element, reason.str(), "give a probability, 0.5 by default");
  }
  const std::string extension = extensionOf(path);
  if (extension != ".bt" && extension != ".ot")
    throw LoadError(path, 0, element, "unknown occupancy map format '" + extension + "'",
                    "give an OctoMap file: .bt (binary) or .ot (with probabilities)");
  std::error_code error;
  if (!std::filesystem::exists(path, error))
    throw LoadError(path, 0, element, "file not found",
                    "check the path; relative paths are taken from the working directory");
  if (std::filesystem::is_directory(path, error))
    throw LoadError(path, 0, element, "is a directory, not an occupancy map file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LoadError(path, 0, element, "cannot read the file", "check its permissions");
  const std::string bytes(std::istreambuf_iterator<char>(in), {});
  if (bytes.empty()) throw LoadError(path, 0, element, "the file is empty");
  const bool binary = extension == ".bt";
  const std::string firstLine = firstHeaderLine(binary);
  if (bytes.rfind(firstLine, 0) != 0)
    throw LoadError(path, 0, element,
                    std::string("not an OctoMap ") + (binary ? "binary (.bt)" : "full (.ot)") +
                        " file: its first line does not start with '" + firstLine + "'",
                    binary ? "a .ot file must be named .ot" : "a .bt file must be named .bt");
  // liboctomap never sees the header, only records checkRecords has walked: it reads them
  // without printing anything.
  const MapHeader header = parseHeader(bytes, path, element);
  checkRecords(bytes, header, binary, path, element);
  auto impl = std::make_unique<OccupancyMap::Impl>();
  impl->tree = std::make_unique<octomap::OcTree>(header.resolution);
  if (header.size > 0) {
    std::istringstream data(bytes.substr(header.dataStart));
    if (binary)
      impl->tree->readBinaryData(data);
    else
      impl->tree->readData(data);
  }
  impl->tree->setOccupancyThres(occupancyThreshold);
  impl->nodes = flattenOccupied(*impl->tree);
  if (impl->nodes.empty()) {
    std::ostringstream reason;
    reason << "no voxel is occupied at occupancy threshold " << occupancyThreshold << " ("
           << impl->tree->getNumLeafNodes() << " leaves)";
    throw LoadError(path, 0, element, reason.str(),
                    "lower the threshold or check that the map is not empty");
  }

  auto map = std::make_shared<OccupancyMap>();
  map->file = path;
  map->resolution = impl->tree->getResolution();
  map->occupancyThreshold = occupancyThreshold;
  map->boundsMin = Vector3::Constant(kInfinity);
  map->boundsMax = Vector3::Constant(-kInfinity);
  for (const MapNode& node : impl->nodes) {
    if (node.childCount != 0) continue;
    ++map->occupiedLeaves;
    map->boundsMin = map->boundsMin.cwiseMin(node.center - Vector3::Constant(node.half));
    map->boundsMax = map->boundsMax.cwiseMax(node.center + Vector3::Constant(node.half));
  }
  map->impl = std::move(impl);
  return map;
}

std::vector<OccupiedLeaf> occupiedLeafCubes(const OccupancyMap& map) {
  std::vector<OccupiedLeaf> leaves;
  leaves.reserve(static_cast<std::size_t>(map.occupiedLeaves));
  for (const MapNode& node : map.impl->nodes)
    if (node.childCount == 0) leaves.push_back({node.center, 2.0 * node.half});
  return leaves;
}

// ---- The exact query ---------------------------------------------------------------------------

struct OccupancyQuery::Impl {
  std::shared_ptr<fcl::Sphered> sphere = std::make_shared<fcl::Sphered>(1.0);
  std::shared_ptr<fcl::Boxd> box = std::make_shared<fcl::Boxd>(1.0, 1.0, 1.0);
  std::shared_ptr<fcl::Cylinderd> cylinder = std::make_shared<fcl::Cylinderd>(1.0, 1.0);
  std::shared_ptr<fcl::Capsuled> capsule = std::make_shared<fcl::Capsuled>(1.0, 1.0);
  std::shared_ptr<fcl::Coned> cone = std::make_shared<fcl::Coned>(1.0, 1.0);
  fcl::CollisionObjectd sphereObject{sphere};
  fcl::CollisionObjectd boxObject{box};
  fcl::CollisionObjectd cylinderObject{cylinder};
  fcl::CollisionObjectd capsuleObject{capsule};
  fcl::CollisionObjectd coneObject{cone};
  /// One voxel cube per level, resized when a map of another resolution is queried.
  std::array<std::shared_ptr<fcl::Boxd>, kLevels> voxels;
  std::array<std::unique_ptr<fcl::CollisionObjectd>, kLevels> voxelObjects;
  detail::DistanceRequests requests;
  fcl::DistanceResultd result;
  fcl::CollisionResultd contacts;
  ShapeDistance candidate;
  struct Entry {
    int node;
    double bound;
  };
  /// Depth first: at most 7 pending siblings per level plus the 8 children of the last.
  std::array<Entry, 8 * kLevels> stack;

  Impl() {
    for (int level = 0; level < kLevels; ++level) {
      voxels[level] = std::make_shared<fcl::Boxd>(1.0, 1.0, 1.0);
      voxelObjects[level] = std::make_unique<fcl::CollisionObjectd>(voxels[level]);
    }
  }

  /// The FCL object of `shape` with its sizes, placed at X_WS.
  fcl::CollisionObjectd& place(const Shape& shape, const SE3& X_WS) {
    const Vector3& s = shape.size;
    fcl::CollisionObjectd* object = nullptr;
    switch (shape.type) {
      case ShapeType::Sphere:
        sphere->radius = s.x();
        sphere->computeLocalAABB();
        object = &sphereObject;
        break;
      case ShapeType::Box:
        box->side = 2.0 * s;
        box->computeLocalAABB();
        object = &boxObject;
        break;
      case ShapeType::Cylinder:
        cylinder->radius = s.x();
        cylinder->lz = s.z();
        cylinder->computeLocalAABB();
        object = &cylinderObject;
        break;
      case ShapeType::Capsule:
        capsule->radius = s.x();
        capsule->lz = s.z();
        capsule->computeLocalAABB();
        object = &capsuleObject;
        break;
      case ShapeType::Cone:
        cone->radius = s.x();
        cone->lz = s.z();
        cone->computeLocalAABB();
        object = &coneObject;
        break;
      case ShapeType::HalfSpace:
      case ShapeType::Mesh:
      case ShapeType::ConvexMesh:
      case ShapeType::OccupancyMap:
        throw std::invalid_argument(std::string("occupancyDistance: unsupported shape ") +
                                    shapeTypeName(shape.type));
    }
    object->setTransform(X_WS.R, X_WS.p);
    object->computeAABB();
    return *object;
  }

  /// The voxel cube of `level` with half edge h.
  fcl::Boxd& voxel(int level, double h) {
    fcl::Boxd& cube = *voxels[level];
    if (cube.side.x() != 2.0 * h) {
      cube.side.setConstant(2.0 * h);
      cube.computeLocalAABB();
    }
    return cube;
  }

  /// The shape and the voxel cube (half edge h) at X_WB by the GJK on convex cores of
  /// collision/gjk.hpp, as for primitive obstacles: exact to rounding for polytopes,
  /// allocation-free, unlike libccd's GJK (FCL's distance(), off by up to 5.9 mm for capsule–box).
  /// Returns false when it cannot say (cores in contact), leaving `out` unspecified.
  static bool separated(const Shape& shape, const SE3& X_WS, double h, const SE3& X_WB,
                        ShapeDistance& out) {
    return detail::convexCoreDistance(shape, X_WS, Shape::box(h, h, h), X_WB, out);
  }

  /// The voxel cube of `level` (half edge h) placed at X_WB.
  fcl::CollisionObjectd& placeVoxel(int level, double h, const SE3& X_WB) {
    voxel(level, h);
    fcl::CollisionObjectd& object = *voxelObjects[level];
    object.setTransform(X_WB.R, X_WB.p);
    object.computeAABB();
    return object;
  }
};

OccupancyQuery::OccupancyQuery() : impl(std::make_unique<Impl>()) {}
OccupancyQuery::~OccupancyQuery() = default;
OccupancyQuery::OccupancyQuery(OccupancyQuery&&) noexcept = default;
OccupancyQuery& OccupancyQuery::operator=(OccupancyQuery&&) noexcept = default;

bool occupancyDistance(const OccupancyMap& map, const SE3& X_WM, const Shape& shape,
                       const SE3& X_WS, double rho0, OccupancyQuery& query, ShapeDistance& out) {
  OccupancyQuery::Impl& q = *query.impl;
  const std::vector<MapNode>& nodes = map.impl->nodes;
  const fcl::CollisionObjectd& objS = q.place(shape, X_WS);
  const SE3 X_MS = X_WM.inverse() * X_WS;
  query.nodesVisited = 1;
  query.exactQueries = 0;
  // The shape's box in the map frame: a cube farther than the best distance from it along an
  // axis is skipped before its bound is computed (most siblings on the way down).
  const fcl::AABBd& local = objS.collisionGeometry()->aabb_local;
  const Vector3 boxCenter = X_MS.actPoint(local.center());
  const Vector3 boxHalf = X_MS.R.cwiseAbs() * (0.5 * (local.max_ - local.min_));

  double best = rho0;
  bool found = false;
  int top = 0;
  q.stack[top++] = {0, lowerBound(shape, X_MS, nodes[0].center, nodes[0].half)};
  while (top > 0) {
    const OccupancyQuery::Impl::Entry entry = q.stack[--top];
    if (entry.bound >= best - kTieTolerance) continue;  // best improved since it was pushed
    const MapNode& node = nodes[entry.node];
    if (node.childCount == 0) {
      if (refinedBound(shape, X_MS, node.center, node.half, entry.bound) >= best - kTieTolerance)
        continue;
      const SE3 X_WB{X_WM.R, X_WM.actPoint(node.center)};
      if (!OccupancyQuery::Impl::separated(shape, X_WS, node.half, X_WB, q.candidate)) {
        // Contact: FCL's signed distance (libccd EPA, which allocates its polytope), as for
        // primitives (collision/distance.hpp).
        const fcl::CollisionObjectd& objB = q.placeVoxel(node.level, node.half, X_WB);
        detail::shapeDistance(shape, X_WS, objS, Shape::box(node.half, node.half, node.half), X_WB,
                              objB, q.requests, q.result, q.contacts, q.candidate);
      }
      ++query.exactQueries;
      if (q.candidate.distance < best) {
        best = q.candidate.distance;
        out = q.candidate;
        found = true;
      }
      continue;
    }
    // Children below the best, pushed largest bound first so that the smallest is opened next.
    std::array<OccupancyQuery::Impl::Entry, 8> children;
    int count = 0;
    for (int c = node.firstChild; c < node.firstChild + node.childCount; ++c) {
      const MapNode& child = nodes[c];
      if (((child.center - boxCenter).cwiseAbs().array() > boxHalf.array() + child.half + best)
              .any())
        continue;
      const double bound = lowerBound(shape, X_MS, child.center, child.half);
      ++query.nodesVisited;
      if (bound < best - kTieTolerance) children[count++] = {c, bound};
    }
    for (int i = 1; i < count; ++i)  // insertion sort, largest bound first
      for (int j = i; j > 0 && children[j - 1].bound < children[j].bound; --j)
        std::swap(children[j - 1], children[j]);
    for (int k = 0; k < count; ++k) q.stack[top++] = children[k];
  }
  return found;
}

// ---- The distance field ------------------------------------------------------------------------

struct OccupancyEdt::Impl {
  std::unique_ptr<octomap::OcTree> tree;  // a copy: DynamicEDTOctomap keeps a mutable pointer
  std::unique_ptr<DynamicEDTOctomap> field;
  Vector3 boxMin = Vector3::Zero();
  Vector3 boxMax = Vector3::Zero();
};

OccupancyEdt::OccupancyEdt() = default;
OccupancyEdt::~OccupancyEdt() = default;
OccupancyEdt::OccupancyEdt(OccupancyEdt&&) noexcept = default;
OccupancyEdt& OccupancyEdt::operator=(OccupancyEdt&&) noexcept = default;

OccupancyEdt makeOccupancyEdt(const OccupancyMap& map, const Vector3& boxMin, const Vector3& boxMax,
                              double maxDistance) {
  if (!((boxMax.array() > boxMin.array()).all() && maxDistance > 0.0))
    throw std::invalid_argument("makeOccupancyEdt: empty box or non-positive maximum distance");
  OccupancyEdt edt;
  edt.resolution = map.resolution;
  edt.maxDistance = maxDistance;
  edt.impl = std::make_unique<OccupancyEdt::Impl>();
  edt.impl->tree = std::make_unique<octomap::OcTree>(*map.impl->tree);
  edt.impl->boxMin = boxMin;
  edt.impl->boxMax = boxMax;
  const auto point = [](const Vector3& v) { return octomap::point3d(v.x(), v.y(), v.z()); };
  edt.impl->field = std::make_unique<DynamicEDTOctomap>(
      static_cast<float>(maxDistance), edt.impl->tree.get(), point(boxMin), point(boxMax), false);
  edt.impl->field->update();
  return edt;
}

EdtSamples makeEdtSamples(const Shape& shape, double spacing) {
  if (!(spacing > 0.0)) throw std::invalid_argument("makeEdtSamples: spacing must be positive");
  EdtSamples samples;
  std::vector<Vector3>& points = samples.points;
  const Vector3& s = shape.size;
  const auto count = [&](double length) {
    return 1 + static_cast<int>(std::ceil(length / spacing));
  };
  // A ring of radius ρ at height z, points `spacing` apart (one point when ρ = 0).
  const auto ring = [&](double rho, double z) {
    const int n = rho > 0.0 ? std::max(3, count(2.0 * M_PI * rho) - 1) : 1;
    for (int k = 0; k < n; ++k) {
      const double angle = 2.0 * M_PI * k / n;
      points.emplace_back(rho * std::cos(angle), rho * std::sin(angle), z);
    }
  };
  // A disc of radius r at height z: concentric rings.
  const auto disc = [&](double r, double z) {
    const int n = count(r) - 1;
    for (int j = 0; j < n; ++j) ring(r * j / n, z);
  };
  const auto along = [&](double a, double b, int n, int k) {
    return n == 1 ? 0.5 * (a + b) : a + (b - a) * k / (n - 1);
  };
  switch (shape.type) {
    case ShapeType::Sphere:
      points.emplace_back(Vector3::Zero());
      samples.radius = s.x();
      break;
    case ShapeType::Capsule: {
      const int n = count(s.z());
      for (int k = 0; k < n; ++k) points.emplace_back(0.0, 0.0, along(-s.z() / 2, s.z() / 2, n, k));
      samples.radius = s.x();
      break;
    }
    case ShapeType::Cylinder: {
      const int n = count(s.z());
      for (int k = 0; k < n; ++k) ring(s.x(), along(-s.z() / 2, s.z() / 2, n, k));
      disc(s.x(), -s.z() / 2);
      disc(s.x(), s.z() / 2);
      break;
    }
    case ShapeType::Cone: {
      const int n = count(std::hypot(s.x(), s.z()));
      for (int k = 0; k < n; ++k) {
        const double t = along(0.0, 1.0, n, k);  // 0 at the base, 1 at the apex
        ring(s.x() * (1.0 - t), -s.z() / 2 + t * s.z());
      }
      disc(s.x(), -s.z() / 2);
      break;
    }
    case ShapeType::Box:
      for (int axis = 0; axis < 3; ++axis) {
        const int a = (axis + 1) % 3, b = (axis + 2) % 3;
        const int na = count(2 * s[a]), nb = count(2 * s[b]);
        for (const double side : {-s[axis], s[axis]})
          for (int i = 0; i < na; ++i)
            for (int j = 0; j < nb; ++j) {
              Vector3 p;
              p[axis] = side;
              p[a] = along(-s[a], s[a], na, i);
              p[b] = along(-s[b], s[b], nb, j);
              points.push_back(p);
            }
      }
      break;
    case ShapeType::HalfSpace:
    case ShapeType::Mesh:
    case ShapeType::ConvexMesh:
    case ShapeType::OccupancyMap:
      throw std::invalid_argument(std::string("makeEdtSamples: unsupported shape ") +
                                  shapeTypeName(shape.type));
  }
  for (const Vector3& p : points) samples.reach = std::max(samples.reach, p.norm());
  samples.reach += samples.radius;
  return samples;
}

bool edtDistance(const OccupancyEdt& edt, const SE3& X_WM, const EdtSamples& samples,
                 const SE3& X_WS, double rho0, ShapeDistance& out) {
  const SE3 X_MS = X_WM.inverse() * X_WS;
  const double h = 0.5 * edt.resolution;
  const float maxDistance = static_cast<float>(edt.maxDistance);
  const DynamicEDTOctomap& field = *edt.impl->field;
  const auto inBox = [&](const Vector3& p) {
    return (p.array() >= edt.impl->boxMin.array()).all() &&
           (p.array() <= edt.impl->boxMax.array()).all();
  };
  // Cull: the field at the shape's origin, less its reach and the field's own error (a voxel
  // diagonal), already beyond ρ0.
  if (inBox(X_MS.p)) {
    const float centre = field.getDistance(octomap::point3d(X_MS.p.x(), X_MS.p.y(), X_MS.p.z()));
    if (centre - samples.reach - 4.0 * h >= rho0) return false;  // clamped: still a bound
  }
  double best = rho0;
  bool found = false;
  for (const Vector3& sample : samples.points) {
    const Vector3 p = X_MS.actPoint(sample);
    if (!inBox(p)) continue;
    float distance = 0.0f;
    octomap::point3d obstacle;
    field.getDistanceAndClosestObstacle(octomap::point3d(p.x(), p.y(), p.z()), distance, obstacle);
    if (!(distance < maxDistance)) continue;  // nothing within the field's reach
    const Vector3 c(obstacle.x(), obstacle.y(), obstacle.z());
    const Vector3 onCube = p.cwiseMax(c - Vector3::Constant(h)).cwiseMin(c + Vector3::Constant(h));
    const Vector3 v = p - onCube;
    const double norm = v.norm();
    if (norm - samples.radius >= best) continue;
    best = norm - samples.radius;
    const Vector3 n_M = norm > 0.0 ? Vector3(v / norm) : Vector3((p - c).normalized());
    out.distance = best;
    out.normal = X_WM.R * n_M;
    out.pointOnB = X_WM.actPoint(onCube);
    out.pointOnA = X_WM.actPoint(p) - samples.radius * out.normal;
    found = true;
  }
  return found;
}

// ---- Writing maps ------------------------------------------------------------------------------

int makeOccupancyMap(const std::vector<MapPrimitive>& scene, double resolution,
                     const std::string& path) {
  const std::string element = "occupancy map";
  checkResolution(resolution, path, 0, element, "give the voxel edge in metres");
  const std::string extension = extensionOf(path);
  if (extension != ".bt" && extension != ".ot")
    throw LoadError(path, 0, element, "unknown occupancy map format '" + extension + "'",
                    "name the file .bt (binary) or .ot (with probabilities)");
  octomap::OcTree tree(resolution);
  for (std::size_t k = 0; k < scene.size(); ++k) {
    const MapPrimitive& primitive = scene[k];
    const std::string name =
        "primitive " + std::to_string(k + 1) + " (" + shapeTypeName(primitive.shape.type) + ")";
    if (primitive.shape.type == ShapeType::HalfSpace ||
        primitive.shape.type == ShapeType::OccupancyMap)
      throw LoadError(path, 0, name, "cannot be rasterized", "use boxes for walls and floors");
    checkShape(primitive.shape, name, path);
    checkPose(primitive.pose, name, path);
    if (!(primitive.occupancy > 0.0 && primitive.occupancy <= 1.0))
      throw LoadError(path, 0, name, "occupancy must be in (0, 1]");
    const float logOdds = primitive.occupancy < 1.0 ? octomap::logodds(primitive.occupancy)
                                                    : tree.getClampingThresMaxLog();
    const fcl::CollisionObjectd object(detail::makeFclGeometry(primitive.shape),
                                       detail::toFcl(primitive.pose));
    const fcl::AABBd& aabb = object.getAABB();
    octomap::OcTreeKey lo, hi;
    if (!tree.coordToKeyChecked(aabb.min_.x(), aabb.min_.y(), aabb.min_.z(), lo) ||
        !tree.coordToKeyChecked(aabb.max_.x(), aabb.max_.y(), aabb.max_.z(), hi))
      throw LoadError(path, 0, name, "lies outside the range of an OctoMap at this resolution");
    octomap::OcTreeKey key;
    for (unsigned x = lo[0]; x <= hi[0]; ++x) {
      for (unsigned y = lo[1]; y <= hi[1]; ++y) {
        for (unsigned z = lo[2]; z <= hi[2]; ++z) {
          key = octomap::OcTreeKey(x, y, z);
          const Vector3 c(tree.keyToCoord(key[0]), tree.keyToCoord(key[1]),
                          tree.keyToCoord(key[2]));
          Vector3 s;
          if (closestPoint(primitive.shape, primitive.pose.actInvPoint(c), s)) continue;
          const octomap::OcTreeNode* node = tree.search(key);
          if (node && node->getLogOdds() >= logOdds) continue;
          tree.setNodeValue(key, logOdds, true);
        }
      }
    }
  }
  tree.updateInnerOccupancy();
  if (extension == ".bt") tree.toMaxLikelihood();  // what writeBinary stores
  tree.prune();
  int occupied = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
    if (tree.isNodeOccupied(*it)) ++occupied;

  const std::string temporary = path + ".tmp" + std::to_string(::getpid());
  bool written = false;
  {
    // The header liboctomap writes (AbstractOcTree::write, writeBinaryConst), written here because
    // its writeBinary also prints " done." on stderr; then the node records.
    std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
    const bool binary = extension == ".bt";
    file << firstHeaderLine(binary)
         << "\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
         << "id " << tree.getTreeType() << "\nsize " << tree.size() << "\nres "
         << tree.getResolution() << "\ndata\n";
    if (binary)
      tree.writeBinaryData(file);
    else
      tree.writeData(file);
    file.close();
    written = file.good();
  }
  std::error_code error;
  if (written) std::filesystem::rename(temporary, path, error);
  if (!written || error) {
    std::filesystem::remove(temporary, error);
    throw LoadError(path, 0, element, "cannot write the file",
                    "check that the directory exists and is writable");
  }
  return occupied;
}

namespace detail {

namespace {

/// A map's stand-in in the broad phase: a geometry whose local box is the map's bounds.
class MapBounds final : public fcl::CollisionGeometryd {
 public:
  MapBounds(const Vector3& min, const Vector3& max) : min_(min), max_(max) {}
  void computeLocalAABB() override {
    aabb_local = fcl::AABBd(min_, max_);
    aabb_center = aabb_local.center();
    aabb_radius = 0.5 * (max_ - min_).norm();
  }

 private:
  Vector3 min_, max_;
};

}  // namespace

std::shared_ptr<fcl::CollisionGeometryd> makeMapBoundsGeometry(const OccupancyMap& map) {
  return std::make_shared<MapBounds>(map.boundsMin, map.boundsMax);
}

}  // namespace detail

}  // namespace cosmos
