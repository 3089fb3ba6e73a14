#include "app/output/replay.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "app/output/atomic_file.hpp"
#include "app/output/format.hpp"
#include "app/world/world.hpp"
#include "collision/collision_model.hpp"
#include "collision/mesh.hpp"
#include "collision/obstacle_motion.hpp"
#include "collision/occupancy_map.hpp"
#include "core/error.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"
#ifdef COSMOS_HAVE_REPLAY_PAGE
#include "app/output/replay_page/assets.hpp"
#endif

namespace cosmos {

namespace {

using json = nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- numbers as the page gets them ----------------------------------------------------------
// Rounded so that the JSON stays small: positions 10 µm, quaternion components 1e-6, plot values 6
// significant digits, times 1 µs. nlohmann prints the shortest text that reads back the same
// double, so a rounded value must be the double nearest to its short decimal: k / 10^d (one
// correctly rounded division by an exact power of ten), not k · 10^−d (0.24000000000000002).
// NaN and ±inf print as null.

double roundDecimals(double x, int decimals) {
  if (!std::isfinite(x)) return x;
  const double scale = std::pow(10.0, decimals);  // exact for 0 ≤ decimals ≤ 22
  return std::round(x * scale) / scale;
}

double roundSignificant(double x, int digits) {
  if (!std::isfinite(x) || x == 0.0) return x;
  const int decimals = digits - 1 - static_cast<int>(std::floor(std::log10(std::abs(x))));
  if (decimals >= 0) return roundDecimals(x, decimals);
  const double unit = std::pow(10.0, -decimals);  // a large x: to a multiple of 10^k
  return std::round(x / unit) * unit;
}

void appendPoint(json& flat, const ReplayPoint& p) {
  for (double c : p) flat.push_back(roundDecimals(c, 5));
}

void appendPose(json& flat, const ReplayPose& X) {
  appendPoint(flat, X.position);
  for (double c : X.orientation) flat.push_back(roundDecimals(c, 6));
}

json limitJson(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

const char* shapeTypeKey(ReplayShapeType type) {
  switch (type) {
    case ReplayShapeType::Sphere:
      return "sphere";
    case ReplayShapeType::Box:
      return "box";
    case ReplayShapeType::Cylinder:
      return "cylinder";
    case ReplayShapeType::Capsule:
      return "capsule";
    case ReplayShapeType::Cone:
      return "cone";
    case ReplayShapeType::HalfSpace:
      return "half-space";
    case ReplayShapeType::Mesh:
      return "mesh";
  }
  return "sphere";
}

json shapeJson(const ReplayShape& shape) {
  json j = {{"type", shapeTypeKey(shape.type)}};
  if (shape.type == ReplayShapeType::Mesh) {
    json v = json::array();
    for (float c : shape.vertices) v.push_back(roundDecimals(c, 5));
    j["vertices"] = std::move(v);
    j["triangles"] = shape.triangles;
  } else {
    j["size"] = {shape.size[0], shape.size[1], shape.size[2]};
  }
  return j;
}

// ---- decimation ----------------------------------------------------------------------------

// Ticks shown in the 3-D view: the first, then each tick at least 1/rate after the last one
// kept, and always the last.
std::vector<std::size_t> viewTicks(const std::vector<double>& times, double rate) {
  std::vector<std::size_t> kept;
  if (times.empty()) return kept;
  const double period = rate > 0.0 ? 1.0 / rate : 0.0;
  kept.push_back(0);
  for (std::size_t i = 1; i < times.size(); ++i)
    if (times[i] - times[kept.back()] >= period * (1.0 - 1e-9)) kept.push_back(i);
  if (kept.back() != times.size() - 1) kept.push_back(times.size() - 1);
  return kept;
}

// Plot buckets: consecutive ticks in the same 1/rate window of time. A bucket of one tick keeps
// it; a longer one keeps two points at its first and last tick's times carrying each series'
// minimum and maximum in the order they occurred (an envelope: no extreme is lost).
struct Bucket {
  std::size_t first = 0;
  std::size_t end = 0;  // one past the last tick
};

std::vector<Bucket> plotBuckets(const std::vector<double>& times, double rate) {
  std::vector<Bucket> buckets;
  if (rate <= 0.0) {
    for (std::size_t i = 0; i < times.size(); ++i) buckets.push_back({i, i + 1});
    return buckets;
  }
  auto bucketOf = [&](std::size_t i) {
    return static_cast<long long>(std::floor((times[i] - times.front()) * rate));
  };
  std::size_t first = 0;
  for (std::size_t i = 1; i <= times.size(); ++i)
    if (i == times.size() || bucketOf(i) != bucketOf(first)) {
      buckets.push_back({first, i});
      first = i;
    }
  return buckets;
}

void appendEnvelope(json& out, const std::vector<double>& v, const Bucket& b) {
  if (b.end - b.first == 1) {
    out.push_back(roundSignificant(v[b.first], 6));
    return;
  }
  std::size_t lo = b.end, hi = b.end;
  for (std::size_t i = b.first; i < b.end; ++i) {
    if (std::isnan(v[i])) continue;
    if (lo == b.end || v[i] < v[lo]) lo = i;
    if (hi == b.end || v[i] > v[hi]) hi = i;
  }
  if (lo == b.end) {
    out.push_back(kNaN);
    out.push_back(kNaN);
    return;
  }
  const std::size_t a = std::min(lo, hi), c = std::max(lo, hi);
  out.push_back(roundSignificant(v[a], 6));
  out.push_back(roundSignificant(v[c], 6));
}

// The grid of a map's leaves: half the smallest edge (an octree's centres and edges are
// multiples of it).
double voxelUnit(const ReplayVoxels& v) {
  return v.edges.empty() ? 1.0 : 0.5 * *std::min_element(v.edges.begin(), v.edges.end());
}

// ---- checks --------------------------------------------------------------------------------

[[noreturn]] void fail(const std::string& element, const std::string& reason) {
  throw LoadError("", 0, "replay scene: " + element, reason);
}

void checkCount(std::size_t have, std::size_t ticks, const std::string& element) {
  if (have != ticks)
    fail(element, std::to_string(have) + " entries for " + std::to_string(ticks) + " ticks");
}

void checkFinite(const ReplayPose& X, const std::string& element) {
  for (double c : X.position)
    if (!std::isfinite(c)) fail(element, "pose has a non-finite position");
  double n2 = 0.0;
  for (double c : X.orientation) {
    if (!std::isfinite(c)) fail(element, "pose has a non-finite quaternion");
    n2 += c * c;
  }
  if (std::abs(n2 - 1.0) > 1e-6)
    fail(element, "pose quaternion is not unit (|q|² = " + std::to_string(n2) + ")");
}

void checkShapeData(const ReplayShape& s, const std::string& element) {
  if (s.type == ReplayShapeType::Mesh) {
    if (s.vertices.size() % 3 != 0 || s.triangles.size() % 3 != 0)
      fail(element, "mesh arrays are not whole vertices and triangles");
    const std::size_t nv = s.vertices.size() / 3;
    for (std::uint32_t k : s.triangles)
      if (k >= nv) fail(element, "mesh triangle index " + std::to_string(k) + " out of range");
    for (float c : s.vertices)
      if (!std::isfinite(c)) fail(element, "mesh has a non-finite vertex");
    return;
  }
  for (double c : s.size)
    if (!std::isfinite(c) || c < 0.0) fail(element, "shape size must be finite and ≥ 0");
}

Eigen::Quaterniond toQuaternion(const Matrix3& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // one of ±q, for stable files
  return q;
}

ReplayPose toPose(const SE3& X) {
  const Eigen::Quaterniond q = toQuaternion(X.R);
  return {{X.p.x(), X.p.y(), X.p.z()}, {q.w(), q.x(), q.y(), q.z()}};
}

ReplayShape toReplayShape(const Shape& s) {
  ReplayShape r;
  switch (s.type) {
    case ShapeType::Sphere:
      r.type = ReplayShapeType::Sphere;
      break;
    case ShapeType::Box:
      r.type = ReplayShapeType::Box;
      break;
    case ShapeType::Cylinder:
      r.type = ReplayShapeType::Cylinder;
      break;
    case ShapeType::Capsule:
      r.type = ReplayShapeType::Capsule;
      break;
    case ShapeType::Cone:
      r.type = ReplayShapeType::Cone;
      break;
    case ShapeType::HalfSpace:
      r.type = ReplayShapeType::HalfSpace;
      break;
    case ShapeType::Mesh:
    case ShapeType::ConvexMesh:
      r.type = ReplayShapeType::Mesh;
      break;
    case ShapeType::OccupancyMap:  // drawn as voxels (replayVoxels), never as one shape
      throw std::logic_error("toReplayShape: an occupancy map is drawn as voxels");
  }
  r.size = {s.size.x(), s.size.y(), s.size.z()};
  if (r.type == ReplayShapeType::Mesh && s.triangleMesh) {
    for (const Vector3& v : s.triangleMesh->vertices)
      r.vertices.insert(r.vertices.end(), {static_cast<float>(v.x()), static_cast<float>(v.y()),
                                           static_cast<float>(v.z())});
    for (const std::array<int, 3>& t : s.triangleMesh->triangles)
      for (int k : t) r.triangles.push_back(static_cast<std::uint32_t>(k));
  }
  return r;
}

// A map's occupied leaves, without poses yet.
ReplayVoxels replayVoxels(const std::string& name, const OccupancyMap& map) {
  ReplayVoxels v;
  v.name = name;
  for (const OccupiedLeaf& leaf : occupiedLeafCubes(map)) {
    v.centres.push_back({leaf.center.x(), leaf.center.y(), leaf.center.z()});
    v.edges.push_back(leaf.edge);
  }
  return v;
}

// Degrees of freedom with a plotted joint: all but a floating base's six.
int firstJointDof(const Model& model) { return model.hasFloatingBase() ? 6 : 0; }
int firstJointQ(const Model& model) { return model.hasFloatingBase() ? 7 : 0; }

std::string formatMillimetres(double metres) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << metres * 1e3 << " mm";
  return s.str();
}

// The first four plots of ReplayPlotIndex, series empty.
void addJointPlots(ReplayScene& scene, const Model& model) {
  const double rho0 = scene.rho0;
  scene.plots.resize(4);
  ReplayPlot& error = scene.plots[kTaskErrorPlot];
  error = {"task_error", "Task-space error", "m", {{"error", {}, -kInf, kInf}}, {}, {}};
  ReplayPlot& clearance = scene.plots[kClearancePlot];
  clearance = {"clearance", "Minimum clearance per link", "m", {}, rho0, "ρ0"};
  for (const ReplayBody& b : scene.bodies)
    if (!b.parts.empty()) clearance.series.push_back({b.name, {}, -kInf, kInf});
  ReplayPlot& torque = scene.plots[kTorquePlot];
  torque = {"torque", "Joint torques", "N·m", {}, {}, {}};
  ReplayPlot& position = scene.plots[kJointPositionPlot];
  position = {"joint_position", "Joint positions", "rad", {}, {}, {}};
  for (int k = firstJointDof(model), iq = firstJointQ(model); k < model.nv; ++k, ++iq) {
    const std::string& joint = model.jointName[model.bodyOfDof[k]];
    torque.series.push_back({joint, {}, -model.effortLimit[k], model.effortLimit[k]});
    position.series.push_back({joint, {}, model.lowerPosition[iq], model.upperPosition[iq]});
  }
}

}  // namespace

const char* replayEventKindName(ReplayEventKind kind) {
  switch (kind) {
    case ReplayEventKind::GoalReached:
      return "goal_reached";
    case ReplayEventKind::Replan:
      return "replan";
    case ReplayEventKind::Saturation:
      return "saturation";
    case ReplayEventKind::Collision:
      return "collision";
    case ReplayEventKind::Stall:
      return "stall";
    case ReplayEventKind::Other:
      return "other";
  }
  return "goal_reached";
}

ReplayEventKind replayEventKindOf(const std::string& name) {
  for (ReplayEventKind kind :
       {ReplayEventKind::GoalReached, ReplayEventKind::Replan, ReplayEventKind::Saturation,
        ReplayEventKind::Collision, ReplayEventKind::Stall})
    if (name == replayEventKindName(kind)) return kind;
  return ReplayEventKind::Other;
}

void checkReplayScene(const ReplayScene& scene) {
  const std::size_t n = scene.times.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(scene.times[i])) fail("times", "tick " + std::to_string(i) + " not finite");
    if (i > 0 && !(scene.times[i] > scene.times[i - 1]))
      fail("times", "not increasing at tick " + std::to_string(i));
  }
  if (!(scene.rho0 > 0.0) || !std::isfinite(scene.rho0)) fail("rho0", "must be finite and > 0");
  for (const ReplayBody& b : scene.bodies) {
    const std::string e = "body '" + b.name + "'";
    checkCount(b.poses.size(), n, e + " poses");
    for (const ReplayPart& p : b.parts) {
      checkShapeData(p.shape, e + " part '" + p.name + "'");
      checkFinite(p.placement, e + " part '" + p.name + "'");
    }
    for (const ReplayPose& X : b.poses) checkFinite(X, e);
  }
  for (const ReplayObstacle& o : scene.obstacles) {
    const std::string e = "obstacle '" + o.name + "'";
    if (o.poses.size() != 1) checkCount(o.poses.size(), n, e + " poses (or exactly 1 if fixed)");
    checkShapeData(o.shape, e);
    for (const ReplayPose& X : o.poses) checkFinite(X, e);
  }
  for (const ReplayVoxels& v : scene.voxels) {
    const std::string e = "voxels '" + v.name + "'";
    if (v.poses.size() != 1) checkCount(v.poses.size(), n, e + " poses (or exactly 1 if fixed)");
    if (v.edges.size() != v.centres.size())
      fail(e, std::to_string(v.edges.size()) + " edges for " + std::to_string(v.centres.size()) +
                  " centres");
    for (double edge : v.edges)
      if (!(edge > 0.0) || !std::isfinite(edge)) fail(e, "voxel edge must be finite and > 0");
    const double unit = voxelUnit(v);
    auto onGrid = [unit](double x) {
      return std::isfinite(x) && std::abs(x / unit - std::round(x / unit)) < 1e-6;
    };
    for (std::size_t k = 0; k < v.centres.size(); ++k)
      if (!onGrid(v.edges[k]) || !std::all_of(v.centres[k].begin(), v.centres[k].end(), onGrid))
        fail(e, "leaf " + std::to_string(k) + " is not on the grid of half the smallest edge");
    for (const ReplayPose& X : v.poses) checkFinite(X, e);
  }
  checkCount(scene.activeGoal.size(), n, "activeGoal");
  for (int g : scene.activeGoal)
    if (g < -1 || g >= static_cast<int>(scene.goals.size()))
      fail("activeGoal", "index " + std::to_string(g) + " is not a goal");
  checkCount(scene.endEffector.size(), n, "endEffector");
  for (const ReplayPoint& p : scene.endEffector)
    for (double c : p)
      if (!std::isfinite(c)) fail("endEffector", "non-finite position");
  checkCount(scene.pairs.size(), n, "pairs");
  for (const ReplayPlot& plot : scene.plots)
    for (const ReplaySeries& s : plot.series)
      checkCount(s.values.size(), n, "plot '" + plot.id + "' series '" + s.name + "'");
}

std::string replaySceneJson(const ReplayScene& scene, const ReplayDecimation& decimation) {
  checkReplayScene(scene);
  const std::vector<std::size_t> view = viewTicks(scene.times, decimation.viewRate);
  const std::vector<Bucket> buckets = plotBuckets(scene.times, decimation.plotRate);

  json j;
  j["format"] = "cosmos-replay";
  j["version"] = 1;
  j["title"] = scene.title;
  j["rho0"] = scene.rho0;
  j["ticks"] = scene.times.size();
  j["duration"] = scene.times.empty() ? 0.0 : scene.times.back() - scene.times.front();

  json times = json::array();
  for (std::size_t i : view) times.push_back(roundDecimals(scene.times[i], 6));
  j["view"] = {{"rate", decimation.viewRate}, {"times", std::move(times)}};

  json bodies = json::array();
  for (const ReplayBody& b : scene.bodies) {
    json parts = json::array();
    for (const ReplayPart& p : b.parts) {
      json placement = json::array();
      appendPose(placement, p.placement);
      parts.push_back({{"name", p.name}, {"shape", shapeJson(p.shape)}, {"placement", placement}});
    }
    json poses = json::array();
    if (!b.parts.empty())
      for (std::size_t i : view) appendPose(poses, b.poses[i]);
    bodies.push_back({{"name", b.name}, {"parts", std::move(parts)}, {"poses", std::move(poses)}});
  }
  j["bodies"] = std::move(bodies);

  json obstacles = json::array();
  for (const ReplayObstacle& o : scene.obstacles) {
    json poses = json::array();
    if (o.poses.size() == 1)
      appendPose(poses, o.poses.front());
    else
      for (std::size_t i : view) appendPose(poses, o.poses[i]);
    obstacles.push_back({{"name", o.name},
                         {"shape", shapeJson(o.shape)},
                         {"moving", o.poses.size() != 1},
                         {"poses", std::move(poses)}});
  }
  j["obstacles"] = std::move(obstacles);

  json voxels = json::array();
  for (const ReplayVoxels& v : scene.voxels) {
    // Integers on the grid of half the smallest edge: 4 short numbers per leaf.
    const double unit = voxelUnit(v);
    json cells = json::array(), poses = json::array();
    for (std::size_t k = 0; k < v.centres.size(); ++k) {
      for (double c : v.centres[k]) cells.push_back(std::llround(c / unit));
      cells.push_back(std::llround(v.edges[k] / unit));
    }
    if (v.poses.size() == 1)
      appendPose(poses, v.poses.front());
    else
      for (std::size_t i : view) appendPose(poses, v.poses[i]);
    voxels.push_back({{"name", v.name},
                      {"moving", v.poses.size() != 1},
                      {"poses", std::move(poses)},
                      {"unit", unit},
                      {"cells", std::move(cells)}});
  }
  j["voxels"] = std::move(voxels);

  json goals = json::array();
  for (const ReplayGoal& g : scene.goals) {
    json position = json::array();
    appendPoint(position, g.position);
    goals.push_back({{"name", g.name},
                     {"position", std::move(position)},
                     {"orientation", g.orientation ? json(*g.orientation) : json(nullptr)},
                     {"intermediate", g.intermediate}});
  }
  j["goals"] = std::move(goals);

  json active = json::array(), hand = json::array(), pairs = json::array();
  for (std::size_t i : view) {
    active.push_back(scene.activeGoal[i]);
    appendPoint(hand, scene.endEffector[i]);
    json tick = json::array();
    for (const ReplayPair& p : scene.pairs[i]) {
      appendPoint(tick, p.pointOnLink);
      appendPoint(tick, p.pointOnOther);
      tick.push_back(roundDecimals(p.distance, 6));
    }
    pairs.push_back(std::move(tick));
  }
  j["activeGoal"] = std::move(active);
  j["endEffector"] = std::move(hand);
  j["pairs"] = std::move(pairs);

  json plotTimes = json::array();
  for (const Bucket& b : buckets) {
    plotTimes.push_back(roundDecimals(scene.times[b.first], 6));
    if (b.end - b.first > 1) plotTimes.push_back(roundDecimals(scene.times[b.end - 1], 6));
  }
  json plots = json::array();
  for (const ReplayPlot& plot : scene.plots) {
    json series = json::array();
    for (const ReplaySeries& s : plot.series) {
      json values = json::array();
      for (const Bucket& b : buckets) appendEnvelope(values, s.values, b);
      series.push_back({{"name", s.name},
                        {"lower", limitJson(s.lower)},
                        {"upper", limitJson(s.upper)},
                        {"values", std::move(values)}});
    }
    plots.push_back({{"id", plot.id},
                     {"title", plot.title},
                     {"unit", plot.unit},
                     {"reference", plot.reference ? json(*plot.reference) : json(nullptr)},
                     {"referenceLabel", plot.referenceLabel},
                     {"series", std::move(series)}});
  }
  j["plots"] = {{"rate", decimation.plotRate}, {"times", std::move(plotTimes)}, {"list", plots}};

  json events = json::array();
  for (const ReplayEvent& e : scene.events)
    events.push_back(
        {{"time", e.time},
         {"kind", e.kind == ReplayEventKind::Other ? e.name : replayEventKindName(e.kind)},
         {"text", e.text}});
  j["events"] = std::move(events);

  if (scene.minClearance)
    j["minClearance"] = {{"value", scene.minClearance->value},
                         {"time", scene.minClearance->time},
                         {"link", scene.minClearance->link},
                         {"text", formatMillimetres(scene.minClearance->value)}};
  else
    j["minClearance"] = nullptr;
  return jsonText(j);
}

void checkReplayPagePath(const std::string& path, const std::string& element) {
  const std::string extension = std::filesystem::path(path).extension().string();
  if (extension != ".html" && extension != ".htm")
    throw LoadError(path, 0, element, "the replay page is an HTML file", "name it OUT.html");
  if (!replayPageAvailable())
    throw LoadError(path, 0, element,
                    "this cosmos was built without the replay page (Node.js and npm were not "
                    "found when CMake ran)",
                    "install the Debian packages nodejs and npm and configure again");
}

#ifdef COSMOS_HAVE_REPLAY_PAGE

bool replayPageAvailable() { return true; }

void writeReplayHtml(const ReplayScene& scene, const std::string& path,
                     const ReplayDecimation& decimation) {
  std::string data = replaySceneJson(scene, decimation);
  // Inside <script type="application/json"> only "</" can end the element early; "\/" is a
  // valid JSON escape of '/', and "</" can occur only inside JSON strings.
  for (std::size_t at = data.find("</"); at != std::string::npos; at = data.find("</", at + 3))
    data.replace(at, 2, "<\\/");
  std::string page = replay_page::htmlShell();
  auto substitute = [&](const std::string& marker, const std::string& text) {
    const std::size_t at = page.find(marker);
    if (at == std::string::npos)
      throw std::logic_error("replay page shell lacks the marker " + marker);
    page.replace(at, marker.size(), text);
  };
  substitute("@COSMOS_TITLE@", escapeMarkup(scene.title));
  substitute("@COSMOS_DATA@", data);
  writeFileAtomically(path, page);
}
#else
bool replayPageAvailable() { return false; }

void writeReplayHtml(const ReplayScene&, const std::string& path, const ReplayDecimation&) {
  throw std::runtime_error(path +
                           ": this cosmos was built without the replay page (Node.js and npm "
                           "were not found when CMake ran; install the Debian packages nodejs "
                           "and npm and configure again)");
}
#endif

ReplayScene makeReplayScene(const Model& model, const CollisionModel& collision, double rho0,
                            std::string title) {
  ReplayScene scene;
  scene.title = std::move(title);
  scene.rho0 = rho0;
  scene.bodies.resize(model.nbodies);
  for (int i = 0; i < model.nbodies; ++i) scene.bodies[i].name = model.bodyName[i];
  for (const LinkGeometry& g : collision.geometries)
    scene.bodies[g.body].parts.push_back({g.name, toReplayShape(g.shape), toPose(g.placement)});
  for (const Obstacle& o : collision.obstacles) {
    if (o.shape.type == ShapeType::OccupancyMap)
      scene.voxels.push_back(replayVoxels(o.name, *o.shape.map));
    else
      scene.obstacles.push_back({o.name, toReplayShape(o.shape), {}});
  }
  addJointPlots(scene, model);
  scene.plots.push_back({"energy", "Field energy", "J", {{"energy", {}, -kInf, kInf}}, {}, {}});
  return scene;
}

void recordReplayTick(ReplayScene& scene, const Model& model, const Data& robotData,
                      const CollisionModel& collision, const CollisionData& collisionData,
                      int endEffectorFrame, const ReplayTickValues& values) {
  const std::string element = "replay tick at t = " + std::to_string(values.time) + " s";
  if (values.q.size() != static_cast<std::size_t>(model.nq) ||
      values.tau.size() != static_cast<std::size_t>(model.nv))
    throw LoadError("", 0, element,
                    "q has " + std::to_string(values.q.size()) + " and τ " +
                        std::to_string(values.tau.size()) + " entries, the model nq = " +
                        std::to_string(model.nq) + " and nv = " + std::to_string(model.nv));
  if (scene.bodies.size() != static_cast<std::size_t>(model.nbodies) ||
      scene.obstacles.size() + scene.voxels.size() != collision.obstacles.size() ||
      scene.plots.size() != 5)
    throw LoadError("", 0, element, "the scene was not made by makeReplayScene for this model");
  if (endEffectorFrame < 0 || endEffectorFrame >= static_cast<int>(model.frames.size()))
    throw LoadError(
        "", 0, element,
        "end-effector frame " + std::to_string(endEffectorFrame) + " is not a frame of the model");

  const std::size_t previous = scene.times.size();  // index of the last tick, if any
  scene.times.push_back(values.time);
  for (int i = 0; i < model.nbodies; ++i) scene.bodies[i].poses.push_back(toPose(robotData.oMi[i]));
  for (std::size_t k = 0, shape = 0, map = 0; k < collision.obstacles.size(); ++k) {
    const bool isMap = collision.obstacles[k].shape.type == ShapeType::OccupancyMap;
    std::vector<ReplayPose>& poses =
        isMap ? scene.voxels[map++].poses : scene.obstacles[shape++].poses;
    if (collision.obstacles[k].motion.moving() || poses.empty())
      poses.push_back(toPose(collisionData.oMo[k]));
  }
  const Vector3 hand = framePlacement(model, robotData, endEffectorFrame).p;
  scene.endEffector.push_back({hand.x(), hand.y(), hand.z()});
  scene.activeGoal.push_back(values.activeGoal);

  // Pairs closer than ρ0 (obstacle and self pairs), each body's clearance to the obstacles, and
  // the deepest penetration of any pair.
  const bool wasColliding =
      !scene.pairs.empty() && std::any_of(scene.pairs.back().begin(), scene.pairs.back().end(),
                                          [](const ReplayPair& p) { return p.distance < 0.0; });
  std::vector<double> bodyMin(model.nbodies, kInf);
  double deepest = kInf;
  int deepestBody = -1;
  std::vector<ReplayPair>& drawn = scene.pairs.emplace_back();
  for (int k = 0; k < collisionData.count; ++k) {
    const Proximity& p = collisionData.proximities[k];
    if (p.obstacle >= 0) bodyMin[p.body] = std::min(bodyMin[p.body], p.distance);
    if (p.distance < deepest) {
      deepest = p.distance;
      deepestBody = p.body;
    }
    if (p.distance < scene.rho0)
      drawn.push_back({{p.pointOnLink.x(), p.pointOnLink.y(), p.pointOnLink.z()},
                       {p.pointOnOther.x(), p.pointOnOther.y(), p.pointOnOther.z()},
                       p.distance});
  }
  if (deepest < 0.0 && !wasColliding)
    scene.events.push_back(
        {values.time,
         ReplayEventKind::Collision,
         model.bodyName[deepestBody] + " penetrates by " + formatMillimetres(-deepest),
         {}});
  std::vector<ReplaySeries>& clearance = scene.plots[kClearancePlot].series;
  std::size_t s = 0;
  for (int i = 0; i < model.nbodies; ++i) {
    if (scene.bodies[i].parts.empty()) continue;
    clearance[s++].values.push_back(std::isfinite(bodyMin[i]) ? bodyMin[i] : kNaN);
    if (std::isfinite(bodyMin[i]) &&
        (!scene.minClearance || bodyMin[i] < scene.minClearance->value))
      scene.minClearance = ReplayMinimum{bodyMin[i], values.time, model.bodyName[i]};
  }

  std::vector<ReplaySeries>& torque = scene.plots[kTorquePlot].series;
  std::vector<ReplaySeries>& position = scene.plots[kJointPositionPlot].series;
  for (int k = firstJointDof(model), iq = firstJointQ(model), j = 0; k < model.nv; ++k, ++iq, ++j) {
    const double limit = model.effortLimit[k];
    const bool saturated = std::abs(values.tau[k]) >= limit;
    if (saturated && (previous == 0 || std::abs(torque[j].values[previous - 1]) < limit)) {
      std::ostringstream text;
      text << torque[j].name << " at its effort limit " << limit << " N·m";
      scene.events.push_back({values.time, ReplayEventKind::Saturation, text.str(), {}});
    }
    torque[j].values.push_back(values.tau[k]);
    position[j].values.push_back(values.q[iq]);
  }
  scene.plots[kTaskErrorPlot].series[0].values.push_back(values.taskError);
  scene.plots[kFieldEnergyPlot].series[0].values.push_back(values.fieldEnergy);
}

// ---- a scene from a run document -----------------------------------------------------------

namespace {

// Reading app/output/run_file.hpp's layout (worlds/RUN_FORMAT.md); json::at throws json::exception
// for a missing key or a wrong type, which replaySceneOfRun turns into a LoadError naming the
// element.

double runNumber(const json& x) { return x.is_null() ? kNaN : x.get<double>(); }

Vector3 runVector(const json& a) {
  if (!a.is_array() || a.size() != 3) throw std::invalid_argument("expected [x, y, z]");
  return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()};
}

SE3 runPose(const json& pose) {
  const json& o = pose.at("orientation");
  if (!o.is_array() || o.size() != 4) throw std::invalid_argument("expected [w, x, y, z]");
  Eigen::Quaterniond q(o[0].get<double>(), o[1].get<double>(), o[2].get<double>(),
                       o[3].get<double>());
  if (!(q.norm() > 0.0)) throw std::invalid_argument("zero quaternion");
  q.normalize();
  return {q.toRotationMatrix(), runVector(pose.at("position"))};
}

ReplayShape runShape(const json& j) {
  const std::string type = j.at("type").get<std::string>();
  ReplayShape r;
  if (type == "sphere") {
    r = {ReplayShapeType::Sphere, {j.at("radius").get<double>(), 0.0, 0.0}, {}, {}};
  } else if (type == "box") {
    const Vector3 half = 0.5 * runVector(j.at("size"));  // the run file gives full edges
    r = {ReplayShapeType::Box, {half.x(), half.y(), half.z()}, {}, {}};
  } else if (type == "cylinder" || type == "capsule") {
    r = {type == "cylinder" ? ReplayShapeType::Cylinder : ReplayShapeType::Capsule,
         {j.at("radius").get<double>(), 0.0, j.at("length").get<double>()},
         {},
         {}};
  } else if (type == "cone") {
    r = {ReplayShapeType::Cone,
         {j.at("radius").get<double>(), 0.0, j.at("height").get<double>()},
         {},
         {}};
  } else if (type == "half_space") {
    r.type = ReplayShapeType::HalfSpace;
  } else if (type == "mesh" || type == "convex_mesh") {
    r.type = ReplayShapeType::Mesh;
    for (const json& v : j.at("vertices"))
      for (double c : runVector(v)) r.vertices.push_back(static_cast<float>(c));
    for (const json& t : j.at("triangles"))
      for (const json& k : t) r.triangles.push_back(k.get<std::uint32_t>());
  } else {
    throw std::invalid_argument("unknown shape type '" + type + "'");
  }
  return r;
}

ObstacleMotion runMotion(const json& j) {
  ObstacleMotion m;
  const std::string type = j.at("type").get<std::string>();
  if (type == "fixed") {
    m.type = MotionType::Fixed;
  } else if (type == "constant_velocity") {
    m.type = MotionType::ConstantVelocity;
    m.velocity = runVector(j.at("velocity"));
  } else if (type == "waypoints") {
    m.type = MotionType::Waypoints;
    for (const json& w : j.at("waypoints"))
      m.waypoints.push_back({w.at("t").get<double>(), runVector(w.at("position"))});
  } else if (type == "sinusoid") {
    m.type = MotionType::Sinusoid;
    m.amplitude = runVector(j.at("amplitude"));
    m.frequency = j.at("frequency").get<double>();
    m.phase = j.at("phase").get<double>();
  } else {
    throw std::invalid_argument("unknown motion type '" + type + "'");
  }
  return m;
}

// An event of the run file in words; any type the page does not know keeps its name and lists
// its fields.
ReplayEvent runEvent(const json& e) {
  const std::string type = e.at("type").get<std::string>();
  ReplayEvent r{e.at("t").get<double>(), replayEventKindOf(type), {}, {}};
  auto goal = [&] { return "goal #" + std::to_string(e.at("goal").get<int>() + 1); };
  std::ostringstream text;
  switch (r.kind) {
    case ReplayEventKind::GoalReached:
      text << goal() << " reached";
      break;
    case ReplayEventKind::Collision:
      text << e.at("link").get<std::string>() << " touches "
           << (e.contains("obstacle") ? e["obstacle"] : e.at("other_link")).get<std::string>()
           << " (distance " << formatMillimetres(e.at("value").get<double>()) << ")";
      break;
    case ReplayEventKind::Saturation:
      text << e.at("joint").get<std::string>() << " at its effort limit (command "
           << e.at("value").get<double>() << " N·m)";
      break;
    case ReplayEventKind::Stall:
      text << "the arm stalled short of " << goal() << " (distance to its target "
           << e.at("value").get<double>() << ")";
      break;
    case ReplayEventKind::Replan:
      text << "new route to " << goal() << " after a stall (planned in "
           << fixed(1e3 * e.at("value").get<double>(), 1) << " ms)";
      break;
    case ReplayEventKind::Other: {
      r.name = type;
      const char* separator = "";
      for (const auto& [key, value] : e.items()) {
        if (key == "t" || key == "type") continue;
        text << separator << key << " "
             << (value.is_string() ? value.get<std::string>() : jsonText(value));
        separator = ", ";
      }
      break;
    }
  }
  r.text = text.str();
  if (r.text.empty()) r.text = type;
  return r;
}

}  // namespace

ReplayScene replaySceneOfRun(const json& run, const std::string& file) {
  std::string element = "format";
  try {
    if (!run.is_object() || run.value("format", "") != "cosmos-run")
      throw LoadError(file, 0, element, "not a cosmos run file",
                      "write one with cosmos run WORLD.yaml --out RUN.json");
    element = "robot.urdf";
    const json& robot = run.at("robot");
    const std::string urdf = robot.at("urdf").get<std::string>();
    std::error_code error;
    if (!std::filesystem::is_regular_file(urdf, error))
      throw LoadError(file, 0, element, "the robot '" + urdf + "' is not found",
                      "the paths in a run file are as the run saw them: replay from the folder "
                      "the run was made in");
    Model model = loadUrdf(urdf);
    element = "robot.base";
    placeRobotBase(model, runPose(robot.at("base")));
    element = "robot.links";
    const json& links = robot.at("links");
    bool same = robot.at("nq").get<int>() == model.nq && robot.at("nv").get<int>() == model.nv &&
                links.size() == static_cast<std::size_t>(model.nbodies);
    for (int i = 0; same && i < model.nbodies; ++i)
      same = links[i].get<std::string>() == model.bodyName[i];
    if (!same)
      throw LoadError(file, 0, element, "'" + urdf + "' is no longer the robot of the run",
                      "its bodies or joints changed since the run was recorded");

    ReplayScene scene;
    const json& summary = run.at("summary");
    element = "summary.clearance_range";
    scene.rho0 = summary.at("clearance_range").get<double>();
    element = "world.name";
    std::ostringstream title;
    title << run.at("world").at("name").get<std::string>() << " — seed "
          << run.at("seed").get<std::uint64_t>() << ", " << run.at("controller").get<std::string>();
    scene.title = title.str();
    scene.bodies.resize(model.nbodies);
    for (int i = 0; i < model.nbodies; ++i) scene.bodies[i].name = model.bodyName[i];
    element = "robot.geometry";
    for (const json& g : robot.at("geometry")) {
      const int body = g.at("body").get<int>();
      if (body < 0 || body >= model.nbodies)
        throw LoadError(file, 0, element, "body " + std::to_string(body) + " is not a link");
      scene.bodies[body].parts.push_back(
          {g.at("link").get<std::string>(), runShape(g), toPose(runPose(g.at("placement")))});
    }

    // Obstacles and maps, with where each one is at t = 0 and how it moves.
    struct Placed {
      SE3 X0;
      ObstacleMotion motion;
      std::vector<ReplayPose>* poses;
    };
    std::vector<Placed> placed;
    const json& obstacles = run.at("obstacles");
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      const json& o = obstacles[k];
      element = "obstacles[" + std::to_string(k) + "]";
      const std::string name = o.at("name").get<std::string>();
      if (o.at("type") == "occupancy_map") {
        const auto map =
            loadOccupancyMap(o.at("file").get<std::string>(), "obstacle '" + name + "'",
                             o.at("threshold").get<double>());
        scene.voxels.push_back(replayVoxels(name, *map));
      } else {
        scene.obstacles.push_back({name, runShape(o), {}});
      }
      placed.push_back({runPose(o.at("pose")), runMotion(o.at("motion")), nullptr});
    }
    for (std::size_t k = 0, shape = 0, map = 0; k < obstacles.size(); ++k)
      placed[k].poses = obstacles[k].at("type") == "occupancy_map"
                            ? &scene.voxels[map++].poses
                            : &scene.obstacles[shape++].poses;
    element = "goals";
    const json& goals = run.at("goals");
    for (std::size_t k = 0; k < goals.size(); ++k) {
      const Vector3 p = runVector(goals[k].at("position"));
      ReplayGoal g{"goal #" + std::to_string(k + 1), {p.x(), p.y(), p.z()}, std::nullopt, false};
      if (!goals[k].at("orientation").is_null()) {
        const Eigen::Quaterniond q(runPose(goals[k]).R);
        g.orientation = std::array{q.w(), q.x(), q.y(), q.z()};
      }
      scene.goals.push_back(g);
    }
    // The planner's intermediate goals (the hand at each waypoint), numbered across the plans
    // as the samples' `waypoint` is.
    element = "plans";
    const int worldGoals = static_cast<int>(scene.goals.size());
    if (run.contains("plans")) {
      for (const json& plan : run.at("plans")) {
        const json& positions = plan.at("positions");
        for (std::size_t j = 0; j < positions.size(); ++j) {
          const Vector3 p = runVector(positions[j]);
          scene.goals.push_back({"goal #" + std::to_string(plan.at("goal").get<int>() + 1) +
                                     " waypoint " + std::to_string(j + 1),
                                 {p.x(), p.y(), p.z()},
                                 std::nullopt,
                                 true});
        }
      }
    }
    addJointPlots(scene, model);
    scene.plots.push_back({"force",
                           "Repulsive force (sum over the active pairs)",
                           "N",
                           {{"force", {}, -kInf, kInf}},
                           {},
                           {}});

    const json& s = run.at("samples");
    const std::size_t n = s.at("t").size();
    for (const char* key : {"q", "tau", "hand", "reference", "goal", "link_distance", "pairs"}) {
      element = std::string("samples.") + key;
      if (s.at(key).size() != n)
        throw LoadError(
            file, 0, element,
            std::to_string(s[key].size()) + " rows for " + std::to_string(n) + " samples");
    }
    Data data(model);
    VectorX q(model.nq);
    std::vector<ReplaySeries>& clearance = scene.plots[kClearancePlot].series;
    std::vector<ReplaySeries>& torque = scene.plots[kTorquePlot].series;
    std::vector<ReplaySeries>& position = scene.plots[kJointPositionPlot].series;
    for (std::size_t k = 0; k < n; ++k) {
      element = "samples (sample " + std::to_string(k) + ")";
      const json &qk = s["q"][k], &tauk = s["tau"][k], &handk = s["hand"][k];
      for (int i = 0; i < model.nq; ++i) q[i] = runNumber(qk.at(i));
      Vector3 hand(runNumber(handk.at(0)), runNumber(handk.at(1)), runNumber(handk.at(2)));
      if (!q.allFinite() || !hand.allFinite()) break;  // a diverged run: replayed up to here
      const double t = s["t"][k].get<double>();
      forwardKinematics(model, data, q);
      scene.times.push_back(t);
      for (int i = 0; i < model.nbodies; ++i) scene.bodies[i].poses.push_back(toPose(data.oMi[i]));
      for (const Placed& p : placed)
        if (p.motion.moving() || p.poses->empty())
          p.poses->push_back(toPose(obstaclePoseAt(p.X0, p.motion, t)));
      scene.endEffector.push_back({hand.x(), hand.y(), hand.z()});
      const int waypoint = s.contains("waypoint") ? s["waypoint"][k].get<int>() : -1;
      const int goal = waypoint >= 0 ? worldGoals + waypoint : s["goal"][k].get<int>();
      if (goal < -1 || goal >= static_cast<int>(scene.goals.size()))
        throw LoadError(file, 0, element, "goal " + std::to_string(goal) + " is not a goal");
      scene.activeGoal.push_back(goal);
      std::vector<ReplayPair>& drawn = scene.pairs.emplace_back();
      double force = 0.0;
      for (const json& p : s["pairs"][k]) {
        drawn.push_back({{p.at(4).get<double>(), p.at(5).get<double>(), p.at(6).get<double>()},
                         {p.at(7).get<double>(), p.at(8).get<double>(), p.at(9).get<double>()},
                         p.at(3).get<double>()});
        force +=
            Vector3(p.at(10).get<double>(), p.at(11).get<double>(), p.at(12).get<double>()).norm();
      }
      const json& distance = s["link_distance"][k];
      std::size_t c = 0;
      for (int i = 0; i < model.nbodies; ++i)
        if (!scene.bodies[i].parts.empty())
          clearance[c++].values.push_back(runNumber(distance.at(i)));
      for (int d = firstJointDof(model), iq = firstJointQ(model), j = 0; d < model.nv;
           ++d, ++iq, ++j) {
        torque[j].values.push_back(runNumber(tauk.at(d)));
        position[j].values.push_back(q[iq]);
      }
      scene.plots[kTaskErrorPlot].series[0].values.push_back(
          (runVector(s["reference"][k]) - hand).norm());
      scene.plots[kFieldEnergyPlot].series[0].values.push_back(force);
    }

    element = "events";
    for (const json& e : run.at("events")) scene.events.push_back(runEvent(e));
    element = "summary.min_clearance";
    if (!summary.at("clearance_link").is_null())
      scene.minClearance = ReplayMinimum{summary.at("min_clearance").get<double>(),
                                         summary.at("clearance_time").get<double>(),
                                         summary.at("clearance_link").get<std::string>() + " to " +
                                             summary.at("clearance_obstacle").get<std::string>()};
    checkReplayScene(scene);
    return scene;
  } catch (const json::exception& e) {
    throw LoadError(file, 0, element, std::string("malformed run file: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw LoadError(file, 0, element, e.what());
  }
}

}  // namespace cosmos
