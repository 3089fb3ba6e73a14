// OMPL joint-space planning: a real-vector state space bounded by the joint limits, a state
// validity checker on the collision world (collision/collision_check.hpp), OMPL's discrete motion
// validator at the stated resolution, any geometric planner by name, and OMPL's path simplifier.
#include "planner/planner.hpp"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/est/ProjEST.h>
#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/pdst/PDST.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/prm/SPARS.h>
#include <ompl/geometric/planners/prm/SPARStwo.h>
#include <ompl/geometric/planners/rlrt/BiRLRT.h>
#include <ompl/geometric/planners/rlrt/RLRT.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/rrt/LazyLBTRRT.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTXstatic.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/SORRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/sst/SST.h>
#include <ompl/geometric/planners/stride/STRIDE.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <mutex>
#include <sstream>

#include "collision/collision_check.hpp"
#include "core/error.hpp"
#include "core/kinematics.hpp"

namespace cosmos {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

constexpr double kLimitTolerance = 1e-9;  // [rad] or [m], inclusive limits as validity.json

using PlannerFactory = ob::PlannerPtr (*)(const ob::SpaceInformationPtr&);

template <class P>
ob::PlannerPtr makePlanner(const ob::SpaceInformationPtr& si) {
  return std::make_shared<P>(si);
}

struct NamedPlanner {
  const char* name;
  PlannerFactory make;
};

// The OMPL 1.5 geometric planners that need nothing but the space information. Left out: the
// multi-threaded pRRT/pSBL, planners that need extra input (TSRRT: a task space, VFRRT: a vector
// field, XXL: a decomposition) and the meta-planners (CForest, AnytimePathShortening).
const std::vector<NamedPlanner>& plannerTable() {
  static const std::vector<NamedPlanner> table = {
      {"RRTConnect", &makePlanner<og::RRTConnect>},
      {"RRT", &makePlanner<og::RRT>},
      {"RRTstar", &makePlanner<og::RRTstar>},
      {"RRTsharp", &makePlanner<og::RRTsharp>},
      {"RRTXstatic", &makePlanner<og::RRTXstatic>},
      {"InformedRRTstar", &makePlanner<og::InformedRRTstar>},
      {"SORRTstar", &makePlanner<og::SORRTstar>},
      {"LBTRRT", &makePlanner<og::LBTRRT>},
      {"LazyLBTRRT", &makePlanner<og::LazyLBTRRT>},
      {"TRRT", &makePlanner<og::TRRT>},
      {"BiTRRT", &makePlanner<og::BiTRRT>},
      {"LazyRRT", &makePlanner<og::LazyRRT>},
      {"PRM", &makePlanner<og::PRM>},
      {"PRMstar", &makePlanner<og::PRMstar>},
      {"LazyPRM", &makePlanner<og::LazyPRM>},
      {"LazyPRMstar", &makePlanner<og::LazyPRMstar>},
      {"SPARS", &makePlanner<og::SPARS>},
      {"SPARStwo", &makePlanner<og::SPARStwo>},
      {"EST", &makePlanner<og::EST>},
      {"BiEST", &makePlanner<og::BiEST>},
      {"ProjEST", &makePlanner<og::ProjEST>},
      {"KPIECE1", &makePlanner<og::KPIECE1>},
      {"BKPIECE1", &makePlanner<og::BKPIECE1>},
      {"LBKPIECE1", &makePlanner<og::LBKPIECE1>},
      {"SBL", &makePlanner<og::SBL>},
      {"STRIDE", &makePlanner<og::STRIDE>},
      {"PDST", &makePlanner<og::PDST>},
      {"FMT", &makePlanner<og::FMT>},
      {"BFMT", &makePlanner<og::BFMT>},
      {"BITstar", &makePlanner<og::BITstar>},
      {"ABITstar", &makePlanner<og::ABITstar>},
      {"AITstar", &makePlanner<og::AITstar>},
      {"SST", &makePlanner<og::SST>},
      {"RLRT", &makePlanner<og::RLRT>},
      {"BiRLRT", &makePlanner<og::BiRLRT>},
  };
  return table;
}

PlannerFactory findPlanner(const std::string& name) {
  for (const NamedPlanner& p : plannerTable())
    if (name == p.name) return p.make;
  return nullptr;
}

void requireFinite(double value, bool positive, const char* option) {
  if (std::isfinite(value) && (!positive || value > 0.0)) return;
  std::ostringstream reason;
  reason << "is " << value << (positive ? " (must be positive and finite)" : " (must be finite)");
  throw LoadError("", 0, std::string("planner ") + option, reason.str());
}

void silenceOmpl() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); });
}

/// The collision world as the planner sees it: kinematics and collision workspaces, the planning
/// time and a count of the states checked.
struct PlanningWorld {
  PlanningWorld(const Model& m, const CollisionModel& c, double clearanceMargin)
      : model(m), collision(c), data(m), cdata(c), clearance(clearanceMargin), q(m.nq) {}

  const Model& model;
  const CollisionModel& collision;
  Data data;
  CollisionCheckData cdata;
  double clearance;
  double time = 0.0;
  long checks = 0;
  VectorX q;

  int jointOutsideLimits(const double* values) const {
    for (int i = 0; i < model.nq; ++i)
      if (values[i] < model.lowerPosition[i] - kLimitTolerance ||
          values[i] > model.upperPosition[i] + kLimitTolerance)
        return i;
    return -1;
  }

  bool valid(const double* values) {
    ++checks;
    if (jointOutsideLimits(values) >= 0) return false;
    for (int i = 0; i < model.nq; ++i) q[i] = values[i];
    forwardKinematics(model, data, q);
    return !inCollision(collision, cdata, data, clearance, time);
  }

  /// Some pair closer than `margin` at q (q within the limits).
  bool closerThan(const VectorX& config, double margin) {
    ++checks;
    forwardKinematics(model, data, config);
    return inCollision(collision, cdata, data, margin, time);
  }
};

/// ρ_k: an upper bound on the distance of every robot geometry point from the axis of DOF k over
/// all configurations — the length of the chain from the joint's origin to the point (joint
/// offsets, prismatic travels, the geometry's offset and bounding radius); 1 for a prismatic DOF.
/// A joint step Δq moves every robot point by at most Σ_k ρ_k |Δq_k|.
VectorX reachBound(const Model& model, const CollisionModel& collision) {
  VectorX rho = VectorX::Zero(model.nv);
  for (int k = 0; k < model.nv; ++k) {
    const int b = model.bodyOfDof[k];
    if (model.jointType[b] == JointType::Prismatic) {
      rho[k] = 1.0;
      continue;
    }
    for (const LinkGeometry& g : collision.geometries) {
      if (g.body < b || g.body >= model.subtreeEnd[b]) continue;
      double length = g.placement.p.norm() + shapeBoundingRadius(g.shape);
      for (int c = g.body; c != b; c = model.parent[c]) {
        length += model.jointPlacement[c].p.norm();
        if (model.jointType[c] == JointType::Prismatic) {
          const int iq = model.idxQ[c];
          length += std::max(std::abs(model.lowerPosition[iq]), std::abs(model.upperPosition[iq]));
        }
      }
      rho[k] = std::max(rho[k], length);
    }
  }
  return rho;
}

/// The straight motion a → b (both within the limits) checked at two levels. Coarse samples at
/// spacing ≤ r (‖Δq‖₂) are tested for a margin clearance + D, D = Σ_k ρ_k |Δq_k| the largest
/// motion of any robot point over one coarse step: a sample that passes certifies the half steps
/// beside it (every point then moves ≤ D/2, a pair's distance changes by ≤ D). Steps with a sample
/// that does not pass are sampled at spacing ≤ rf and each state is tested for the clearance.
bool verifyMotion(PlanningWorld& w, const VectorX& rho, const VectorX& a, const VectorX& b,
                  double r, double rf) {
  const VectorX delta = b - a;
  const int n = std::max(1, static_cast<int>(std::ceil(delta.norm() / r)));
  const double D = rho.dot(delta.cwiseAbs()) / n;
  std::vector<char> near(n + 1);
  for (int k = 0; k <= n; ++k)
    near[k] = w.closerThan(a + delta * (static_cast<double>(k) / n), w.clearance + D);
  const int m = std::max(1, static_cast<int>(std::ceil(delta.norm() / n / rf)));
  for (int k = 0; k < n; ++k) {
    if (!near[k] && !near[k + 1]) continue;
    for (int j = 0; j <= m; ++j)
      if (w.closerThan(a + delta * ((k + static_cast<double>(j) / m) / n), w.clearance))
        return false;
  }
  return true;
}

class ValidityChecker final : public ob::StateValidityChecker {
 public:
  ValidityChecker(const ob::SpaceInformationPtr& si, PlanningWorld& world)
      : ob::StateValidityChecker(si), world_(world) {}
  bool isValid(const ob::State* state) const override {
    return world_.valid(state->as<ob::RealVectorStateSpace::StateType>()->values);
  }

 private:
  PlanningWorld& world_;
};

double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string jointName(const Model& model, int i) { return model.jointName[model.bodyOfDof[i]]; }

}  // namespace

const std::vector<std::string>& plannerNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const NamedPlanner& p : plannerTable()) n.emplace_back(p.name);
    return n;
  }();
  return names;
}

void checkPlannerOptions(const PlannerOptions& options) {
  if (!findPlanner(options.algorithm)) {
    std::string known;
    for (const std::string& n : plannerNames()) known += (known.empty() ? "" : ", ") + n;
    throw LoadError("", 0, "planner algorithm '" + options.algorithm + "'",
                    "unknown OMPL geometric planner", "one of " + known);
  }
  requireFinite(options.timeLimit, true, "time limit");
  requireFinite(options.clearance, false, "clearance");
  requireFinite(options.resolution, true, "resolution");
  if (options.range != 0.0) requireFinite(options.range, true, "range");
  requireFinite(options.simplifyTimeLimit, true, "simplification time limit");
}

struct JointSpacePlanner::Impl {
  Impl(const Model& m, const CollisionModel& c, PlannerOptions o)
      : model(m), options(std::move(o)), world(m, c, options.clearance) {}

  const Model& model;
  PlannerOptions options;
  PlanningWorld world;
  PlannerFactory factory = nullptr;
  std::shared_ptr<ob::RealVectorStateSpace> space;
  VectorX rho;  ///< reachBound

  /// Space information whose motion validator checks at spacing ≤ resolution [rad].
  ob::SpaceInformationPtr makeSpaceInformation(double resolution) {
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(std::make_shared<ValidityChecker>(si, world));
    // OMPL's resolution is a fraction of the space's extent (its L2 diameter).
    si->setStateValidityCheckingResolution(std::min(1.0, resolution / space->getMaximumExtent()));
    si->setup();
    return si;
  }

  void setState(ob::State* state, const VectorX& q) const {
    for (int i = 0; i < model.nq; ++i)
      state->as<ob::RealVectorStateSpace::StateType>()->values[i] = q[i];
  }
  /// One OMPL query at planning resolution r within timeLimit [s]: the simplified path in `path`
  /// (empty when none), OMPL's status returned; times added to result.
  std::string search(const VectorX& start, const std::vector<const VectorX*>& goals, double r,
                     double timeLimit, PlanResult& result, std::vector<VectorX>& path) {
    if (options.seed > 0) ompl::RNG::setSeed(options.seed);
    const ob::SpaceInformationPtr si = makeSpaceInformation(r);
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> state(space);
    setState(state.get(), start);
    pdef->addStartState(state);
    auto goalStates = std::make_shared<ob::GoalStates>(si);
    for (const VectorX* g : goals) {
      setState(state.get(), *g);
      goalStates->addState(state);
    }
    pdef->setGoal(goalStates);
    if (!options.optimize) {
      // An infinite cost threshold: the first solution satisfies the objective.
      auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
      objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
      pdef->setOptimizationObjective(objective);
    }
    const ob::PlannerPtr planner = factory(si);
    if (options.range > 0.0 && planner->params().hasParam("range"))
      planner->params().setParam("range", std::to_string(options.range));
    planner->setProblemDefinition(pdef);
    planner->setup();

    const auto tSearch = std::chrono::steady_clock::now();
    const ob::PlannerStatus status = planner->solve(timeLimit);
    result.planningTime += secondsSince(tSearch);
    if (status != ob::PlannerStatus::EXACT_SOLUTION) return status.asString();

    og::PathGeometric& solution = *pdef->getSolutionPath()->as<og::PathGeometric>();
    if (options.simplify) {
      const auto tSimplify = std::chrono::steady_clock::now();
      og::PathSimplifier simplifier(si);
      const ob::PlannerTerminationCondition ptc =
          ob::timedPlannerTerminationCondition(options.simplifyTimeLimit);
      if (options.smooth) {
        simplifier.simplify(solution, ptc);
      } else {
        // OMPL's simplify() without its B-spline pass: random vertex shortcuts, then shortcuts
        // between points inside segments, each repeated while it shortens the path (at most 5×).
        bool shorter = true;
        for (int k = 0; k < 5 && shorter && !ptc.eval(); ++k)
          shorter = simplifier.reduceVertices(solution);
        if (!ptc.eval()) simplifier.collapseCloseVertices(solution);
        shorter = true;
        for (int k = 0; k < 5 && shorter && !ptc.eval(); ++k)
          shorter = simplifier.shortcutPath(solution);
      }
      result.simplifyTime += secondsSince(tSimplify);
    }
    for (const ob::State* s : solution.getStates()) path.push_back(toVector(s));
    return status.asString();
  }

  VectorX toVector(const ob::State* state) const {
    const double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    return Eigen::Map<const VectorX>(v, model.nq);
  }
};

JointSpacePlanner::JointSpacePlanner(const Model& model, const CollisionModel& collision,
                                     PlannerOptions options) {
  checkPlannerOptions(options);
  const std::string robot = model.sourceFile.empty() ? model.name : model.sourceFile;
  if (model.hasFloatingBase())
    throw LoadError(robot, 0, "planner", "a floating-base model cannot be planned in joint space",
                    "plan for a fixed-base arm");
  for (int i = 0; i < model.nq; ++i)
    if (!std::isfinite(model.lowerPosition[i]) || !std::isfinite(model.upperPosition[i]))
      throw LoadError(robot, 0, "joint '" + jointName(model, i) + "'",
                      "the planner needs finite position limits",
                      "give the joint a <limit lower upper> (continuous joints are not planned)");
  silenceOmpl();
  impl_ = std::make_unique<Impl>(model, collision, std::move(options));
  Impl& I = *impl_;
  I.factory = findPlanner(I.options.algorithm);
  I.space = std::make_shared<ob::RealVectorStateSpace>(model.nq);
  ob::RealVectorBounds bounds(model.nq);
  for (int i = 0; i < model.nq; ++i) {
    bounds.setLow(i, model.lowerPosition[i]);
    bounds.setHigh(i, model.upperPosition[i]);
  }
  I.space->setBounds(bounds);
  I.rho = reachBound(model, collision);
}

JointSpacePlanner::~JointSpacePlanner() = default;
JointSpacePlanner::JointSpacePlanner(JointSpacePlanner&&) noexcept = default;
JointSpacePlanner& JointSpacePlanner::operator=(JointSpacePlanner&&) noexcept = default;

const PlannerOptions& JointSpacePlanner::options() const { return impl_->options; }

StateCheck JointSpacePlanner::checkState(const VectorX& q, double time) {
  Impl& I = *impl_;
  PlanningWorld& w = I.world;
  StateCheck check;
  std::ostringstream reason;
  if (q.size() != I.model.nq || !q.allFinite()) {
    check.valid = false;
    reason << "configuration of size " << q.size() << " with finite entries expected, size "
           << I.model.nq;
    check.reason = reason.str();
    return check;
  }
  check.joint = w.jointOutsideLimits(q.data());
  if (check.joint >= 0) {
    const int i = check.joint;
    const bool below = q[i] < I.model.lowerPosition[i];
    check.valid = false;
    reason << jointName(I.model, i) << " = " << q[i]
           << (below ? " below its lower" : " above its upper") << " limit "
           << (below ? I.model.lowerPosition[i] : I.model.upperPosition[i]);
    check.reason = reason.str();
    return check;
  }
  forwardKinematics(I.model, w.data, q);
  if (inCollision(w.collision, w.cdata, w.data, w.clearance, time)) {
    const CollisionPair& p = w.cdata.hit;
    const LinkGeometry& g = w.collision.geometries[p.geometry];
    check.valid = false;
    check.collision = true;
    check.pair = p;
    reason << g.name << " (" << g.link << ") within " << w.clearance << " m of ";
    if (p.self) {
      const LinkGeometry& other = w.collision.geometries[p.other];
      reason << other.name << " (" << other.link << ")";
    } else {
      reason << "obstacle '" << w.collision.obstacles[p.other].name << "'";
    }
    check.reason = reason.str();
  }
  return check;
}

bool JointSpacePlanner::checkMotion(const VectorX& a, const VectorX& b, double time,
                                    double resolution) {
  PlanningWorld& w = impl_->world;
  const double step = resolution > 0.0 ? resolution : impl_->options.resolution;
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  w.time = time;
  VectorX q(a.size());
  for (int k = 0; k <= n; ++k) {
    q = a + (b - a) * (static_cast<double>(k) / n);
    if (!w.valid(q.data())) return false;
  }
  return true;
}

PlanResult JointSpacePlanner::plan(const VectorX& start, const VectorX& goal, double time) {
  return plan(start, std::vector<VectorX>{goal}, time);
}

PlanResult JointSpacePlanner::plan(const VectorX& start, const std::vector<VectorX>& goals,
                                   double time) {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = threadCpuSeconds();
  Impl& I = *impl_;
  PlanningWorld& w = I.world;
  w.checks = 0;
  w.time = time;
  PlanResult result;
  auto finish = [&](std::string status) {
    result.status = std::move(status);
    result.statesChecked = w.checks;
    result.totalTime = secondsSince(t0);
    result.cpuTime = threadCpuSeconds() - cpu0;
    return result;
  };

  const StateCheck startCheck = checkState(start, time);
  ++w.checks;
  if (!startCheck.valid) return finish("invalid start: " + startCheck.reason);
  std::vector<const VectorX*> validGoals;
  std::string goalReason = "no goal given";
  for (const VectorX& g : goals) {
    const StateCheck c = checkState(g, time);
    ++w.checks;
    if (c.valid)
      validGoals.push_back(&g);
    else
      goalReason = c.reason;
  }
  if (validGoals.empty()) return finish("invalid goal: " + goalReason);

  // Attempts at the planning resolution, halved after each path that fails the verification,
  // until one passes or the resolution reaches the verification's (whose own check then
  // suffices), all within the time limit.
  const auto tSearch = std::chrono::steady_clock::now();
  const double rf = I.options.verifyResolution;
  for (double r = I.options.resolution;; r /= 2.0) {
    ++result.attempts;
    result.resolution = r;
    const double remaining = I.options.timeLimit - secondsSince(tSearch);
    if (remaining <= 0.0) return finish("Timeout");
    std::vector<VectorX> path;
    const std::string status = I.search(start, validGoals, r, remaining, result, path);
    if (path.empty()) return finish(status);
    const bool last = rf <= 0.0 || r <= rf;
    bool verified = true;
    for (std::size_t k = 1; k < path.size() && verified && !last; ++k)
      verified = verifyMotion(w, I.rho, path[k - 1], path[k], r, rf);
    if (verified) {
      result.path = std::move(path);
      result.success = true;
      return finish(status);
    }
  }
}

PlanResult planPath(const Model& model, const CollisionModel& collision, const VectorX& start,
                    const VectorX& goal, const PlannerOptions& options, double time) {
  JointSpacePlanner planner(model, collision, options);
  return planner.plan(start, goal, time);
}

}  // namespace cosmos
