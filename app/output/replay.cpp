// The replay page (replay.hpp) from a scene: the scene's checks, its JSON for the page (numbers
// rounded, ticks decimated for the 3-D view and bucketed into envelopes for the plots), event
// names, and the self-contained HTML page written atomically (replay_page/README.md).

#include "app/output/replay.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "app/output/atomic_file.hpp"
#include "app/output/format.hpp"
#include "collision/mesh.hpp"
#include "core/error.hpp"
#ifdef COSMOS_HAVE_REPLAY_PAGE
#include "app/output/replay_page/assets.hpp"
#endif

namespace cosmos {

namespace {

using json = nlohmann::json;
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
  for (const auto& [arrows, element] :
       {std::pair{&scene.contacts, "contacts"}, {&scene.constraintForces, "constraintForces"}}) {
    if (!arrows->empty()) checkCount(arrows->size(), n, element);
    for (const std::vector<ReplayArrow>& tick : *arrows)
      for (const ReplayArrow& a : tick)
        for (std::size_t c = 0; c < 3; ++c)
          if (!std::isfinite(a.point[c]) || !std::isfinite(a.force[c]))
            fail(element, "non-finite point or force");
  }
  for (const ReplayConstraint& c : scene.constraints)
    for (double x : c.anchor)
      if (!std::isfinite(x)) fail("constraint '" + c.name + "'", "non-finite anchor");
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
  // Arrows per displayed frame, 6 numbers each (point, force); none: an empty list.
  auto arrowsJson = [&view](const std::vector<std::vector<ReplayArrow>>& arrows) {
    json out = json::array();
    if (arrows.empty()) return out;
    for (std::size_t i : view) {
      json tick = json::array();
      for (const ReplayArrow& a : arrows[i]) {
        appendPoint(tick, a.point);
        for (double c : a.force) tick.push_back(roundSignificant(c, 6));
      }
      out.push_back(std::move(tick));
    }
    return out;
  };
  j["contacts"] = arrowsJson(scene.contacts);
  j["constraintForces"] = arrowsJson(scene.constraintForces);
  json constraints = json::array();
  for (const ReplayConstraint& c : scene.constraints) {
    json anchor = json::array();
    appendPoint(anchor, c.anchor);
    constraints.push_back({{"name", c.name}, {"anchor", std::move(anchor)}, {"held", c.held}});
  }
  j["constraints"] = std::move(constraints);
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

}  // namespace cosmos
