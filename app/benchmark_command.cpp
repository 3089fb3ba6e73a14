#include "app/benchmark_command.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

#include "app/atomic_file.hpp"
#include "app/batch.hpp"
#include "app/episode.hpp"
#include "app/format.hpp"
#include "app/parallel.hpp"
#include "app/replay.hpp"
#include "app/run_file.hpp"
#include "app/world_yaml.hpp"
#include "core/error.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"

namespace cosmos {

namespace {

using nlohmann::json;

json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw LoadError(path, 0, "", "cannot open file",
                    "give the MotionBenchMaker folder, e.g. shared/benchmarks/mbm");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw LoadError(path, 0, "", std::string("malformed JSON: ") + e.what());
  }
}

/// obj[key], which must exist and have the given type.
const json& field(const json& obj, const char* key, json::value_t type, const std::string& file,
                  const std::string& element) {
  if (!obj.is_object() || !obj.contains(key))
    throw LoadError(file, 0, element, std::string("missing field '") + key + "'");
  const json& v = obj.at(key);
  const bool numberOk = type == json::value_t::number_float && v.is_number();
  if (v.type() != type && !numberOk)
    throw LoadError(file, 0, element + "." + key,
                    std::string("expected ") + json(type).type_name() + ", found " + v.type_name());
  return v;
}

double number(const json& obj, const char* key, const std::string& file,
              const std::string& element) {
  return field(obj, key, json::value_t::number_float, file, element).get<double>();
}

VectorX numbers(const json& array, int size, const std::string& file, const std::string& element) {
  if (!array.is_array() || static_cast<int>(array.size()) != size)
    throw LoadError(file, 0, element, "expected an array of " + std::to_string(size) + " numbers");
  VectorX v(size);
  for (int i = 0; i < size; ++i) {
    if (!array[i].is_number())
      throw LoadError(file, 0, element, "entry " + std::to_string(i) + " is not a number");
    v[i] = array[i].get<double>();
  }
  return v;
}

MbmObstacle readObstacle(const json& o, const std::string& file, const std::string& element) {
  MbmObstacle obstacle;
  obstacle.name = field(o, "name", json::value_t::string, file, element).get<std::string>();
  const std::string where = element + " '" + obstacle.name + "'";
  const std::string type = field(o, "type", json::value_t::string, file, where).get<std::string>();
  const VectorX p = numbers(field(o, "position", json::value_t::array, file, where), 3, file,
                            where + ".position");
  const VectorX q = numbers(field(o, "quat_wxyz", json::value_t::array, file, where), 4, file,
                            where + ".quat_wxyz");
  // The source quaternions are unit to 1e-9 and not renormalised by the converter (README).
  obstacle.pose.R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  obstacle.pose.p = p;
  if (type == "box") {
    const VectorX h = numbers(field(o, "half_extents", json::value_t::array, file, where), 3, file,
                              where + ".half_extents");
    obstacle.shape = Shape::box(h[0], h[1], h[2]);
  } else if (type == "cylinder") {
    obstacle.shape =
        Shape::cylinder(number(o, "radius", file, where), number(o, "length", file, where));
  } else if (type == "sphere") {
    obstacle.shape = Shape::sphere(number(o, "radius", file, where));
  } else {
    throw LoadError(file, 0, where + ".type", "unknown obstacle type '" + type + "'",
                    "box, cylinder or sphere");
  }
  checkShape(obstacle.shape, where, file);
  return obstacle;
}

std::string seconds(double s) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << 1e3 * s;
  return out.str();
}

std::string millimetres(double m) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << 1e3 * m;
  return out.str();
}

constexpr const char* kPandaHandFrame = "panda_hand_tcp";

// The episode of a problem; with a replay page, recorded and, when it fails, written there.
MbmClosedLoopOutcome runClosedLoop(const WorldSpec& world, const std::string& replayPage) {
  EpisodeOptions options;
  options.record = !replayPage.empty();
  Episode episode(world, options);
  const EpisodeResult r = episode.run();
  MbmClosedLoopOutcome o;
  o.run = true;
  o.success = r.success;
  o.collided = r.collisions > 0;
  o.timeToGoal = r.timeToGoal;
  o.minClearance = r.minClearance;
  o.plans = static_cast<int>(r.plans.size());
  o.replans = r.replans;
  o.stalls = r.stalls;
  o.planningTime = r.planningTime;
  if (!r.failures.empty()) o.failure = r.failures.front();
  o.planned =
      std::any_of(r.plans.begin(), r.plans.end(), [](const PlanRecord& p) { return p.success; });
  if (options.record && !r.success) {
    writeReplayHtml(replaySceneOfRun(runDocument(episode, r), world.file), replayPage);
    o.replay = std::filesystem::path(replayPage).filename().string();
  }
  return o;
}

// Each selected problem as DIR/STEM.yaml, read back by loadWorld; one it refuses is removed.
void exportWorlds(const std::vector<WorldSpec>& worlds, const std::vector<std::string>& stems,
                  const std::string& dir, MbmBenchmarkReport& report) {
  std::filesystem::create_directories(dir);
  for (std::size_t k = 0; k < worlds.size(); ++k) {
    const std::string file = (std::filesystem::path(dir) / (stems[k] + ".yaml")).string();
    writeFileAtomically(file, worldYaml(worlds[k]));
    try {
      loadWorld(file);
      ++report.worldsExported;
    } catch (const WorldError& e) {
      std::filesystem::remove(file);
      report.worldsNotExported.push_back(worlds[k].name + ": " + e.problems().front().message);
    }
  }
}

std::vector<MbmClosedLoopSummary> summarizeClosedLoop(const MbmBenchmarkReport& report) {
  std::vector<MbmClosedLoopSummary> rows;
  for (const MbmFamilySummary& f : report.summaries) {
    MbmClosedLoopSummary row;
    row.family = f.family;
    std::vector<double> times;
    row.minClearanceMin = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < report.outcomes.size(); ++k) {
      const MbmClosedLoopOutcome& c = report.closedLoop[k];
      if (!c.run || (f.family != "all" && report.outcomes[k].family != f.family)) continue;
      ++row.runs;
      row.successes += c.success ? 1 : 0;
      row.collisions += c.collided ? 1 : 0;
      row.replans += c.replans;
      if (c.success) times.push_back(c.timeToGoal);
      row.minClearanceMin = std::min(row.minClearanceMin, c.minClearance);
    }
    row.successRate = row.runs > 0 ? double(row.successes) / row.runs : 0.0;
    row.timeToGoalMedian = percentile(times, 50.0);
    if (row.runs == 0) row.minClearanceMin = 0.0;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

std::string mbmFileStem(const std::string& family, const std::string& id) {
  const std::string prefix = family + "/";
  std::string stem = family + "_" + (id.rfind(prefix, 0) == 0 ? id.substr(prefix.size()) : id);
  for (char& c : stem)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '_') c = '_';
  return stem;
}

const std::vector<std::pair<std::string, std::string>>& pandaSrdfDisabledPairs() {
  static const std::vector<std::pair<std::string, std::string>> pairs = {
      {"panda_link0", "panda_link1"},       {"panda_link0", "panda_link2"},
      {"panda_link0", "panda_link3"},       {"panda_link0", "panda_link4"},
      {"panda_link1", "panda_link2"},       {"panda_link1", "panda_link3"},
      {"panda_link1", "panda_link4"},       {"panda_link2", "panda_link3"},
      {"panda_link2", "panda_link4"},       {"panda_link2", "panda_link6"},
      {"panda_link3", "panda_link4"},       {"panda_link3", "panda_link5"},
      {"panda_link3", "panda_link6"},       {"panda_link3", "panda_link7"},
      {"panda_link4", "panda_link5"},       {"panda_link4", "panda_link6"},
      {"panda_link4", "panda_link7"},       {"panda_link5", "panda_link6"},
      {"panda_link6", "panda_link7"},       {"panda_hand", "panda_leftfinger"},
      {"panda_hand", "panda_rightfinger"},  {"panda_leftfinger", "panda_rightfinger"},
      {"panda_hand", "panda_link3"},        {"panda_hand", "panda_link4"},
      {"panda_hand", "panda_link6"},        {"panda_hand", "panda_link7"},
      {"panda_leftfinger", "panda_link3"},  {"panda_leftfinger", "panda_link4"},
      {"panda_leftfinger", "panda_link6"},  {"panda_leftfinger", "panda_link7"},
      {"panda_link3", "panda_rightfinger"}, {"panda_link4", "panda_rightfinger"},
      {"panda_link6", "panda_rightfinger"}, {"panda_link7", "panda_rightfinger"}};
  return pairs;
}

std::string mbmFailureKind(const MbmClosedLoopOutcome& o) {
  if (o.success) return "";
  if (o.collided) return "collided";
  if (!o.planned) return "no plan";
  return o.stalls > 0 ? "stalled" : "not reached";
}

WorldSpec mbmProblemWorld(const MbmProblem& problem, const std::string& urdf,
                          const std::vector<std::pair<std::string, std::string>>& disabledPairs,
                          const MbmBenchmarkOptions& options, const std::string& file) {
  const Model model = loadUrdf(urdf);
  const int frame = model.frameIndex(kPandaHandFrame);
  if (frame < 0)
    throw LoadError(urdf, 0, kPandaHandFrame,
                    "the Panda with its hand has no frame 'panda_hand_tcp'",
                    "use worlds/robots/panda_hand.urdf");
  if (problem.goal.size() != model.nq)
    throw LoadError(file, 0, "problem '" + problem.id + "'", "goal size differs from the robot's");
  WorldSpec w;
  w.file = file;
  w.name = problem.id;
  w.description = "MotionBenchMaker problem " + problem.id;
  w.robot.urdf = urdf;
  w.robot.frame = kPandaHandFrame;
  w.robot.q0 = problem.start;
  w.robot.v0 = VectorX::Zero(model.nv);
  w.robot.q0Range = VectorX::Zero(model.nq);
  w.robot.qLower = model.lowerPosition;
  w.robot.qUpper = model.upperPosition;
  w.robot.modelError = options.modelError;
  if (options.payload > 0.0)
    w.robot.payload = PayloadSpec{options.payload, Vector3::Zero(), !options.payloadUnknown};
  w.simulation.duration = options.duration;
  w.simulation.seed = 1;
  w.controller.task = TaskType::Pose;
  w.fields.wMax = 1.0;  // [rad/s] the hand turns toward a distant goal orientation at this rate
  w.fields.disabledPairs = disabledPairs;
  for (const MbmObstacle& o : problem.obstacles) {
    ObstacleSpec spec;
    spec.name = o.name;
    spec.shape = o.shape;
    spec.pose = o.pose;
    w.obstacles.push_back(std::move(spec));
  }
  GoalSpec goal;
  goal.joints = problem.goal;
  goal.jointTolerance = 0.05;  // the benchmark's criterion: every joint within 0.05 rad …
  goal.dwell = 0.2;            // … for 0.2 s
  Data data(model);
  forwardKinematics(model, data, problem.goal);
  const SE3 pose = framePlacement(model, data, frame);
  goal.position = pose.p;
  goal.orientation = Eigen::Quaterniond(pose.R);
  w.goals.push_back(goal);
  w.planner.mode = options.closedLoopPlanner;
  w.planner.options = options.planner;
  w.planner.options.clearance = options.closedLoopClearance;
  // A carrot sliding along the route through dense waypoints (planner/README.md §3): the hand
  // follows the route's own task-space path instead of straight lines between waypoints handed
  // over one by one (those, 0.1 rad apart and passed at 0.12 rad, visited at ≈ 0.3 rad/s), and
  // the arm stays within 0.2 rad of the route (0.3 rad, without the v_max bound, touched the
  // cage in 2 of 15 runs).
  w.planner.waypointStep = 0.1;
  w.planner.waypointTolerance = 0.2;
  w.planner.waypointSpeed = 2.0;
  return w;
}

std::vector<std::string> loadMbmFamilyNames(const std::string& dir) {
  const std::string file = dir + "/index.json";
  std::vector<std::string> names;
  if (!std::filesystem::exists(file)) {
    if (!std::filesystem::is_directory(dir))
      throw LoadError(dir, 0, "", "no such folder",
                      "give the MotionBenchMaker folder, e.g. shared/benchmarks/mbm");
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
      const std::filesystem::path& path = entry.path();
      if (path.extension() != ".json" || !entry.is_regular_file()) continue;
      const json doc = readJson(path.string());
      if (doc.is_object() && doc.value("format", "") == "mbm-neutral-json/1")
        names.push_back(path.stem().string());
    }
    if (error || names.empty())
      throw LoadError(dir, 0, "", "no index.json and no MotionBenchMaker family file",
                      "a family file FAMILY.json has \"format\": \"mbm-neutral-json/1\"");
    std::sort(names.begin(), names.end());
    return names;
  }
  const json index = readJson(file);
  for (const auto& [name, entry] :
       field(index, "families", json::value_t::object, file, "index").items())
    names.push_back(name);
  return names;
}

std::vector<MbmProblem> loadMbmFamily(const std::string& file) {
  const json doc = readJson(file);
  const std::string family =
      field(doc, "family", json::value_t::string, file, "family file").get<std::string>();
  std::vector<MbmProblem> problems;
  const json& list = field(doc, "problems", json::value_t::array, file, "family file");
  for (std::size_t k = 0; k < list.size(); ++k) {
    const json& p = list[k];
    MbmProblem problem;
    const std::string element = "problems[" + std::to_string(k) + "]";
    problem.id = field(p, "id", json::value_t::string, file, element).get<std::string>();
    const std::string where = "problem '" + problem.id + "'";
    problem.family = family;
    const json& start = field(p, "start", json::value_t::array, file, where);
    problem.start = numbers(start, static_cast<int>(start.size()), file, where + ".start");
    const json& goals = field(p, "goals", json::value_t::array, file, where);
    if (goals.size() != 1)
      throw LoadError(file, 0, where + ".goals", "expected exactly one goal configuration",
                      "MotionBenchMaker problems as VAMP packs them have one joint goal");
    problem.goal =
        numbers(goals[0], static_cast<int>(problem.start.size()), file, where + ".goals[0]");
    const json& obstacles = field(p, "obstacles", json::value_t::array, file, where);
    for (std::size_t j = 0; j < obstacles.size(); ++j)
      problem.obstacles.push_back(
          readObstacle(obstacles[j], file, where + " obstacle " + std::to_string(j)));
    problems.push_back(std::move(problem));
  }
  return problems;
}

std::vector<std::pair<std::string, std::string>> loadMbmDisabledPairs(const std::string& file) {
  const json doc = readJson(file);
  const json& self = field(doc, "self_collision", json::value_t::object, file, "robot");
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const json& p : field(self, "disabled_pairs", json::value_t::array, file, "self_collision"))
    pairs.emplace_back(
        field(p, "link1", json::value_t::string, file, "disabled pair").get<std::string>(),
        field(p, "link2", json::value_t::string, file, "disabled pair").get<std::string>());
  return pairs;
}

std::map<std::string, MbmReferenceValidity> loadMbmValidity(const std::string& file) {
  const json doc = readJson(file);
  std::map<std::string, MbmReferenceValidity> validity;
  for (const auto& [id, entry] :
       field(doc, "problems", json::value_t::object, file, "validity").items()) {
    const json& capsule = field(entry, "urdf_capsule", json::value_t::object, file, id);
    validity[id] = {field(capsule, "start_valid", json::value_t::boolean, file, id).get<bool>(),
                    field(capsule, "goal_valid", json::value_t::boolean, file, id).get<bool>()};
  }
  return validity;
}

MbmBenchmarkReport runMbmBenchmark(const MbmBenchmarkOptions& options,
                                   const std::function<void(int, int)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  checkPlannerOptions(options.planner);
  if (!options.html.empty()) {
    if (!options.closedLoop)
      throw LoadError(options.html, 0, "--html",
                      "replay pages are of closed-loop runs, and --plan-only runs none",
                      "drop --plan-only");
    const std::string extension = std::filesystem::path(options.html).extension().string();
    if (extension == ".html" || extension == ".htm")
      throw LoadError(options.html, 0, "--html",
                      "names the folder of the replay pages (and their index.html), not a page",
                      "give a folder, e.g. --html failures");
    checkReplayPagePath(options.html + "/index.html");
  }
  MbmBenchmarkReport report;
  const Model model = loadUrdf(options.robot);
  CollisionOptions collisionOptions;
  const std::string spheres = options.dir + "/panda_spheres.json";
  report.disabledPairsFromFile = std::filesystem::exists(spheres);
  collisionOptions.disabledLinkPairs =
      report.disabledPairsFromFile ? loadMbmDisabledPairs(spheres) : pandaSrdfDisabledPairs();
  const CollisionModel robot = loadCollisionModel(model, options.robot, collisionOptions);
  if (options.closedLoop && !(options.duration > 0.0))
    throw LoadError("", 0, "--duration", "the closed-loop duration must be > 0 s");
  const std::string validity = options.dir + "/validity.json";
  report.validityFromFile = std::filesystem::exists(validity);
  const std::map<std::string, MbmReferenceValidity> reference =
      report.validityFromFile ? loadMbmValidity(validity)
                              : std::map<std::string, MbmReferenceValidity>{};

  report.familiesFromIndex = std::filesystem::exists(options.dir + "/index.json");
  std::vector<std::string> families = loadMbmFamilyNames(options.dir);
  if (!options.family.empty()) {
    if (std::find(families.begin(), families.end(), options.family) == families.end()) {
      std::string known;
      for (const std::string& f : families) known += (known.empty() ? "" : ", ") + f;
      throw LoadError(options.dir + "/index.json", 0, "--family " + options.family,
                      "no such family", "one of " + known);
    }
    families = {options.family};
  }
  std::vector<MbmProblem> problems;
  std::vector<std::string> problemFiles;
  for (const std::string& f : families) {
    std::vector<MbmProblem> list = loadMbmFamily(options.dir + "/" + f + ".json");
    if (options.limit > 0 && static_cast<int>(list.size()) > options.limit)
      list.resize(options.limit);
    for (MbmProblem& p : list) {
      if (p.start.size() != model.nq)
        throw LoadError(options.dir + "/" + f + ".json", 0, "problem '" + p.id + "'",
                        "start has " + std::to_string(p.start.size()) + " joints, the robot " +
                            std::to_string(model.nq));
      problems.push_back(std::move(p));
      problemFiles.push_back(options.dir + "/" + f + ".json");
    }
  }

  const int total = static_cast<int>(problems.size());
  std::vector<std::string> stems;
  std::set<std::string> distinct;
  for (int k = 0; k < total; ++k) {
    stems.push_back(mbmFileStem(problems[k].family, problems[k].id));
    if (!distinct.insert(stems.back()).second &&
        (!options.html.empty() || !options.exportWorlds.empty()))
      throw LoadError(problemFiles[k], 0, "problem '" + problems[k].id + "'",
                      "another problem has the file name " + stems.back(),
                      "give every problem its own id");
  }
  if (!options.exportWorlds.empty()) {
    std::vector<WorldSpec> worlds;
    for (int k = 0; k < total; ++k)
      worlds.push_back(mbmProblemWorld(problems[k], options.robot,
                                       collisionOptions.disabledLinkPairs, options,
                                       problemFiles[k]));
    exportWorlds(worlds, stems, options.exportWorlds, report);
  }
  if (!options.html.empty()) std::filesystem::create_directories(options.html);

  // Problems are independent: workers take them in turn (one planner and episode per problem).
  report.outcomes.resize(total);
  report.closedLoop.resize(total);
  parallelFor(
      total, options.jobs,
      [&](int k) {
        report.outcomes[k] =
            planMbmProblem(model, robot, problems[k], options.planner, options.recheckResolution);
        if (options.closedLoop && !report.outcomes[k].skipped) {
          report.closedLoop[k] = runClosedLoop(
              mbmProblemWorld(problems[k], options.robot, collisionOptions.disabledLinkPairs,
                              options, problemFiles[k]),
              options.html.empty()
                  ? ""
                  : (std::filesystem::path(options.html) / (stems[k] + ".html")).string());
        }
      },
      progress);
  if (report.validityFromFile) {
    for (const MbmOutcome& o : report.outcomes) {
      const auto it = reference.find(o.id);
      if (it == reference.end()) {
        report.validityDisagreements.push_back(o.id + ": not in validity.json");
        continue;
      }
      const std::pair<const char*, std::pair<bool, bool>> states[] = {
          {"start", {o.startValid, it->second.startValid}},
          {"goal", {o.goalValid, it->second.goalValid}}};
      for (const auto& [name, verdicts] : states) {
        ++report.validityStates;
        if (verdicts.first == verdicts.second) {
          ++report.validityAgreements;
        } else {
          report.validityDisagreements.push_back(
              o.id + " " + name + ": ours " + (verdicts.first ? "valid" : "invalid") +
              ", validity.json " + (verdicts.second ? "valid" : "invalid"));
        }
      }
    }
  }
  report.summaries = summarizeMbm(report.outcomes);
  report.closedLoopSummaries = summarizeClosedLoop(report);
  report.wallTime = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!options.html.empty()) {
    for (const MbmClosedLoopOutcome& c : report.closedLoop)
      report.replaysWritten += c.replay.empty() ? 0 : 1;
    writeFileAtomically((std::filesystem::path(options.html) / "index.html").string(),
                        mbmFailuresHtml(report, options));
  }
  return report;
}

std::string formatMbmReport(const MbmBenchmarkReport& report, const MbmBenchmarkOptions& options) {
  std::ostringstream s;
  const PlannerOptions& p = options.planner;
  s << "MotionBenchMaker, OMPL " << p.algorithm << " (time limit " << p.timeLimit
    << " s, clearance " << p.clearance << " m, resolution " << p.resolution << " rad, "
    << (p.simplify ? (p.smooth ? "shortcut + B-spline" : "shortcut") : "no simplification")
    << ", seed " << p.seed << ")\nrobot " << options.robot << "\n";
  if (options.closedLoop && (options.modelError > 0.0 || options.payload > 0.0))
    s << "closed loop: model error " << options.modelError << ", payload " << options.payload
      << " kg at " << kPandaHandFrame
      << (options.payloadUnknown ? " (unknown to the controller)" : "") << "\n";
  if (!report.familiesFromIndex) {
    s << "index.json not found in " << options.dir << ": the families of its family files (";
    for (const MbmFamilySummary& f : report.summaries)
      if (f.family != "all") s << (&f == report.summaries.data() ? "" : ", ") << f.family;
    s << ")\n";
  }
  if (!report.disabledPairsFromFile)
    s << "panda_spheres.json not found in " << options.dir
      << ": self-collision pairs disabled as in the Panda SRDF (" << pandaSrdfDisabledPairs().size()
      << " pairs, built in)\n";
  if (!report.validityFromFile) {
    int valid = 0;
    for (const MbmOutcome& o : report.outcomes) valid += o.startValid && o.goalValid ? 1 : 0;
    s << "validity.json not found in " << options.dir << ": start/goal validity computed (" << valid
      << " of " << report.outcomes.size() << " valid)\n";
  }
  s << "\n";
  s << "times: wall clock of the whole query, median and 95th percentile; CPU: median thread CPU\n"
       "time (below the wall clock on a loaded machine); states: median states checked; recheck:\n"
       "paths with an invalid state when re-checked at the --recheck resolution\n\n";
  s << std::left << std::setw(18) << "family" << std::right << std::setw(9) << "problems"
    << std::setw(9) << "skipped" << std::setw(14) << "plan success" << std::setw(13)
    << "median [ms]" << std::setw(10) << "p95 [ms]" << std::setw(10) << "CPU [ms]" << std::setw(9)
    << "states" << std::setw(9) << "recheck";
  if (options.closedLoop)
    s << std::setw(13) << "closed loop" << std::setw(11) << "collided" << std::setw(13)
      << "t goal [s]" << std::setw(14) << "min clr [mm]" << std::setw(9) << "replans";
  s << "\n";
  for (const MbmFamilySummary& f : report.summaries) {
    std::ostringstream rate;
    rate << std::fixed << std::setprecision(1) << 100.0 * f.planSuccessRate << " %";
    s << std::left << std::setw(18) << f.family << std::right << std::setw(9) << f.problems
      << std::setw(9) << f.skipped << std::setw(14) << rate.str() << std::setw(13)
      << seconds(f.planTimeMedian) << std::setw(10) << seconds(f.planTimeP95) << std::setw(10)
      << seconds(f.planCpuTimeMedian) << std::setw(9) << f.statesCheckedMedian << std::setw(9)
      << f.recheckFailures;
    if (options.closedLoop) {
      const MbmClosedLoopSummary& c =
          report.closedLoopSummaries[static_cast<std::size_t>(&f - report.summaries.data())];
      std::ostringstream closed, time;
      closed << std::fixed << std::setprecision(1) << 100.0 * c.successRate << " %";
      time << std::fixed << std::setprecision(2) << c.timeToGoalMedian;
      s << std::setw(13) << closed.str() << std::setw(11) << c.collisions << std::setw(13)
        << time.str() << std::setw(14) << millimetres(c.minClearanceMin) << std::setw(9)
        << c.replans;
    }
    s << "\n";
  }
  if (report.validityFromFile)
    s << "\nvalidity.json (urdf_capsule): " << report.validityAgreements << " of "
      << report.validityStates << " start/goal verdicts agree\n";
  else
    s << "\n";
  for (const std::string& d : report.validityDisagreements) s << "  disagrees: " << d << "\n";
  int failures = 0;
  for (const MbmOutcome& o : report.outcomes) {
    if (o.skipped) s << "  skipped " << o.id << " (" << o.skipReason << ")\n";
    if (!o.skipped && !o.planSuccess) ++failures;
  }
  for (const MbmOutcome& o : report.outcomes)
    if (!o.skipped && !o.planSuccess) s << "  not planned " << o.id << ": " << o.status << "\n";
  for (std::size_t k = 0; k < report.outcomes.size(); ++k) {
    const MbmClosedLoopOutcome& c = report.closedLoop[k];
    if (c.run && !c.success)
      s << "  closed loop failed " << report.outcomes[k].id << " (" << mbmFailureKind(c)
        << "): " << c.failure << " (" << c.plans << " plans, " << c.stalls << " stalls)\n";
  }
  s << "planning failures: " << failures << "\n";
  if (!options.exportWorlds.empty()) {
    s << "world files: " << report.worldsExported << " of " << report.outcomes.size()
      << " problems written to " << options.exportWorlds << " (FAMILY_N.yaml)\n";
    for (const std::string& n : report.worldsNotExported) s << "  not exported " << n << "\n";
  }
  if (!options.html.empty())
    s << "replay pages: " << report.replaysWritten << " closed-loop failures written to "
      << options.html << ", listed in "
      << (std::filesystem::path(options.html) / "index.html").string() << "\n";
  s << "wall time " << std::fixed << std::setprecision(1) << report.wallTime << " s\n";
  return s.str();
}

std::string mbmFailuresHtml(const MbmBenchmarkReport& report, const MbmBenchmarkOptions& options) {
  const auto e = [](const std::string& text) { return escapeMarkup(text); };
  int runs = 0, failed = 0;
  for (const MbmClosedLoopOutcome& c : report.closedLoop) {
    runs += c.run ? 1 : 0;
    failed += c.run && !c.success ? 1 : 0;
  }
  std::ostringstream s;
  s << reportPageHead("COSMOS benchmark mbm — " + std::to_string(failed) + " closed-loop failures");
  s << "<h1>MotionBenchMaker closed-loop failures</h1>\n<p id=\"summary\">" << failed << " of "
    << runs << " closed-loop runs <b class=\"" << (failed == 0 ? "pass\">reached" : "fail\">failed")
    << "</b> (problems of <code>" << e(options.dir) << "</code>, " << options.duration
    << " s allowed, planner " << e(options.planner.algorithm) << "). Each page replays the run as "
    << "the benchmark recorded it.</p>\n";
  if (failed == 0) {
    s << "<p id=\"failures\">Every closed-loop run reached its goal configuration without "
         "contact.</p>\n";
  } else {
    s << "<table id=\"failures\">\n<tr><th class=\"name\">problem</th><th class=\"name\">why</th>"
         "<th class=\"name\">first failed criterion</th><th>plans</th><th>stalls</th>"
         "<th>min clearance [mm]</th><th class=\"name\">replay</th>"
      << (options.exportWorlds.empty() ? "" : "<th class=\"name\">reproduce</th>") << "</tr>\n";
    for (std::size_t k = 0; k < report.closedLoop.size(); ++k) {
      const MbmClosedLoopOutcome& c = report.closedLoop[k];
      if (!c.run || c.success) continue;
      s << "<tr><td class=\"name\">" << e(report.outcomes[k].id) << "</td><td class=\"name\">"
        << e(mbmFailureKind(c)) << "</td><td class=\"name\">" << e(c.failure) << "</td><td>"
        << c.plans << "</td><td>" << c.stalls << "</td><td>" << fixed(1e3 * c.minClearance, 1)
        << "</td><td class=\"name\">";
      if (!c.replay.empty())
        s << "<a class=\"replay\" href=\"" << e(c.replay) << "\">replay</a>";
      else
        s << "<span class=\"note\">—</span>";
      s << "</td>";
      if (!options.exportWorlds.empty()) {
        const std::string world =
            (std::filesystem::path(options.exportWorlds) /
             (mbmFileStem(report.outcomes[k].family, report.outcomes[k].id) + ".yaml"))
                .string();
        s << "<td class=\"name\"><code>cosmos run " << e(world) << " --html OUT.html</code></td>";
      }
      s << "</tr>\n";
    }
    s << "</table>\n";
  }
  s << "</body>\n</html>\n";
  return s.str();
}

nlohmann::json mbmReportJson(const MbmBenchmarkReport& report, const MbmBenchmarkOptions& options) {
  auto nullable = [&](double x) { return options.closedLoop ? json(x) : json(nullptr); };
  auto summaryJson = [&](const MbmFamilySummary& f) {
    const MbmClosedLoopSummary& c =
        report.closedLoopSummaries[static_cast<std::size_t>(&f - report.summaries.data())];
    return json{{"problems", f.problems},
                {"closed_loop_success", nullable(c.successRate)},
                {"collisions", options.closedLoop ? json(c.collisions) : json(nullptr)},
                {"time_to_goal_median", nullable(c.timeToGoalMedian)},
                {"min_clearance_min", nullable(c.minClearanceMin)},
                {"replans", options.closedLoop ? json(c.replans) : json(nullptr)},
                {"skipped", f.skipped},
                {"plan_success", f.planSuccessRate},
                {"plan_time_median", f.planTimeMedian},
                {"plan_time_p95", f.planTimeP95},
                {"plan_cpu_time_median", f.planCpuTimeMedian},
                {"states_checked_median", f.statesCheckedMedian},
                {"recheck_failures", f.recheckFailures}};
  };
  json families = json::object(), problems = json::array(), skipped = json::array();
  json all;
  for (const MbmFamilySummary& f : report.summaries) {
    if (f.family == "all")
      all = summaryJson(f);
    else
      families[f.family] = summaryJson(f);
  }
  for (std::size_t k = 0; k < report.outcomes.size(); ++k) {
    const MbmOutcome& o = report.outcomes[k];
    const MbmClosedLoopOutcome& c = report.closedLoop[k];
    if (o.skipped) {
      skipped.push_back({{"id", o.id}, {"reason", o.skipReason}});
      continue;
    }
    json problem = {{"id", o.id},
                    {"plan_success", o.planSuccess},
                    {"plan_time", o.planTime},
                    {"plan_cpu_time", o.planCpuTime},
                    {"states_checked", o.statesChecked},
                    {"recheck_valid", o.recheckValid},
                    {"attempts", o.attempts},
                    {"closed_loop_success", nullptr},
                    {"collided", nullptr},
                    {"time_to_goal", nullptr},
                    {"min_clearance", nullptr},
                    {"replans", nullptr},
                    {"stalls", nullptr},
                    {"failure", nullptr},
                    {"failure_kind", nullptr}};
    if (c.run) {
      problem["closed_loop_success"] = c.success;
      problem["collided"] = c.collided;
      problem["time_to_goal"] = c.timeToGoal >= 0.0 ? json(c.timeToGoal) : json(nullptr);
      problem["min_clearance"] = c.minClearance;
      problem["replans"] = c.replans;
      problem["stalls"] = c.stalls;
      problem["failure"] = c.failure.empty() ? json(nullptr) : json(c.failure);
      problem["failure_kind"] = c.success ? json(nullptr) : json(mbmFailureKind(c));
    }
    problems.push_back(problem);
  }
  const PlannerOptions& p = options.planner;
  return {{"families", families},
          {"all", all},
          {"problems", problems},
          {"skipped", skipped},
          {"validity",
           {{"source", report.validityFromFile ? "validity.json" : "computed"},
            {"states", report.validityStates},
            {"agree", report.validityAgreements},
            {"disagreements", report.validityDisagreements}}},
          {"planner",
           {{"algorithm", p.algorithm},
            {"time_limit", p.timeLimit},
            {"clearance", p.clearance},
            {"resolution", p.resolution},
            {"simplify", p.simplify},
            {"smooth", p.smooth},
            {"seed", p.seed},
            {"range", p.range},
            {"verify_resolution", p.verifyResolution},
            {"recheck_resolution", options.recheckResolution}}},
          {"closed_loop",
           {{"enabled", options.closedLoop},
            {"duration", options.duration},
            {"planner", options.closedLoopPlanner == PlannerMode::Always ? "always" : "auto"},
            {"clearance", options.closedLoopClearance},
            {"model_error", options.modelError},
            {"payload", options.payload},
            {"payload_known", !options.payloadUnknown}}}};
}

}  // namespace cosmos
