// OMPL joint-space planning: a real-vector state space bounded by the joint limits, a state
// validity checker on the collision world (collision/collision_check.hpp), OMPL's discrete motion
// validator at the stated resolution, any geometric planner by name, and OMPL's path simplifier;
// every RNG seeded from the plan's seed (planner.hpp, "Determinism").
#include "planner/planner.hpp"

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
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

#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>

#include "collision/collision_check.hpp"
#include "core/error.hpp"
#include "core/kinematics.hpp"
#include "planner/sphere_model.hpp"

namespace cosmos {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

constexpr double kLimitTolerance = 1e-9;  // [rad] or [m], inclusive limits as validity.json

// Seeding. OMPL 1.5 makes an RNG (ompl::RNG) with a seed drawn from one process-wide generator in
// these places on our planners' paths (found by listing the callers of ompl::RNG::RNG() in
// libompl.so.1.5.2): state samplers, the planners' own rng_, PathSimplifier, the pivot selector of
// every GNAT nearest-neighbour structure, the random projection of a RealVectorStateSpace (remade
// at each space setup), the informed samplers, KPIECE's discretizations and STRIDE's tree. The
// first three are seeded here (SeededSampler, SeededPlanner, SeededSimplifier) from the search's
// own std::mt19937; GNAT's pivots do not change its (exact) answers; the planners that use the
// others are Serialized.
enum class Seeding {
  Local,       ///< every RNG that matters seeded from the plan's seed: plans run in parallel
  Serialized,  ///< RNGs out of reach: searches one at a time, after ompl::RNG::setSeed(seed)
  Threaded,    ///< seeded like Local, but two threads of the planner race: not reproducible
};

/// Held while OMPL makes RNGs outside a Serialized search (each draws from OMPL's process-wide
/// seed generator, whose sequence a Serialized search replays) and through a Serialized search's
/// setup and solve. Recursive: the sampler allocator takes it inside a Serialized search too.
std::recursive_mutex& omplSeedMutex() {
  static std::recursive_mutex mutex;
  return mutex;
}

using Clock = std::chrono::steady_clock;

/// Locks omplSeedMutex() and returns the time spent waiting for it, which the caller adds to its
/// deadline: a search's time limit does not count the time other searches hold the lock.
Clock::duration lockOmpl(std::unique_lock<std::recursive_mutex>& lock) {
  const Clock::time_point t0 = Clock::now();
  lock = std::unique_lock<std::recursive_mutex>(omplSeedMutex());
  return Clock::now() - t0;
}

using PlannerFactory = ob::PlannerPtr (*)(const ob::SpaceInformationPtr&, std::uint_fast32_t);

/// Planner P with its own RNG, where it has one (rng_, protected in every OMPL 1.5 planner that has
/// one), seeded; BiTRRT, LazyPRM, LazyPRMstar, FMT and BFMT have none.
template <class P>
class SeededPlanner final : public P {
 public:
  SeededPlanner(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : P(si) {
    if constexpr (requires(SeededPlanner & p) { p.rng_; }) this->rng_.setLocalSeed(seed);
  }
};

template <class P>
ob::PlannerPtr makePlanner(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) {
  return std::make_shared<SeededPlanner<P>>(si, seed);
}

/// The uniform sampler of a RealVectorStateSpace with a given seed (StateSampler::rng_ is
/// protected). Valid-state samplers draw from it too (UniformValidStateSampler).
class SeededSampler final : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed)
      : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

/// OMPL's path simplifier (random shortcuts) with a given seed.
class SeededSimplifier final : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed)
      : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

struct NamedPlanner {
  const char* name;
  PlannerFactory make;
  Seeding seeding;
};

// The OMPL 1.5 geometric planners that need nothing but the space information. Left out: the
// multi-threaded pRRT/pSBL, planners that need extra input (TSRRT: a task space, VFRRT: a vector
// field, XXL: a decomposition) and the meta-planners (CForest, AnytimePathShortening). Serialized:
// informed samplers (InformedRRTstar, SORRTstar, BITstar, ABITstar, AITstar), a random projection
// (KPIECE1, BKPIECE1, LBKPIECE1, ProjEST, SBL, PDST) or a GNAT it samples from (STRIDE). Threaded:
// a solution-checking thread beside the roadmap's (PRM, PRMstar, SPARS, SPARStwo).
const std::vector<NamedPlanner>& plannerTable() {
  using enum Seeding;
  static const std::vector<NamedPlanner> table = {
      {"RRTConnect", &makePlanner<og::RRTConnect>, Local},
      {"RRT", &makePlanner<og::RRT>, Local},
      {"RRTstar", &makePlanner<og::RRTstar>, Local},
      {"RRTsharp", &makePlanner<og::RRTsharp>, Local},
      {"RRTXstatic", &makePlanner<og::RRTXstatic>, Local},
      {"InformedRRTstar", &makePlanner<og::InformedRRTstar>, Serialized},
      {"SORRTstar", &makePlanner<og::SORRTstar>, Serialized},
      {"LBTRRT", &makePlanner<og::LBTRRT>, Local},
      {"LazyLBTRRT", &makePlanner<og::LazyLBTRRT>, Local},
      {"TRRT", &makePlanner<og::TRRT>, Local},
      {"BiTRRT", &makePlanner<og::BiTRRT>, Local},
      {"LazyRRT", &makePlanner<og::LazyRRT>, Local},
      {"PRM", &makePlanner<og::PRM>, Threaded},
      {"PRMstar", &makePlanner<og::PRMstar>, Threaded},
      {"LazyPRM", &makePlanner<og::LazyPRM>, Local},
      {"LazyPRMstar", &makePlanner<og::LazyPRMstar>, Local},
      {"SPARS", &makePlanner<og::SPARS>, Threaded},
      {"SPARStwo", &makePlanner<og::SPARStwo>, Threaded},
      {"EST", &makePlanner<og::EST>, Local},
      {"BiEST", &makePlanner<og::BiEST>, Local},
      {"ProjEST", &makePlanner<og::ProjEST>, Serialized},
      {"KPIECE1", &makePlanner<og::KPIECE1>, Serialized},
      {"BKPIECE1", &makePlanner<og::BKPIECE1>, Serialized},
      {"LBKPIECE1", &makePlanner<og::LBKPIECE1>, Serialized},
      {"SBL", &makePlanner<og::SBL>, Serialized},
      {"STRIDE", &makePlanner<og::STRIDE>, Serialized},
      {"PDST", &makePlanner<og::PDST>, Serialized},
      {"FMT", &makePlanner<og::FMT>, Local},
      {"BFMT", &makePlanner<og::BFMT>, Local},
      {"BITstar", &makePlanner<og::BITstar>, Serialized},
      {"ABITstar", &makePlanner<og::ABITstar>, Serialized},
      {"AITstar", &makePlanner<og::AITstar>, Serialized},
      {"SST", &makePlanner<og::SST>, Local},
      {"RLRT", &makePlanner<og::RLRT>, Local},
      {"BiRLRT", &makePlanner<og::BiRLRT>, Local},
  };
  return table;
}

const NamedPlanner* findPlanner(const std::string& name) {
  for (const NamedPlanner& p : plannerTable())
    if (name == p.name) return &p;
  return nullptr;
}

/// Throws LoadError "planner OPTION: is VALUE UNIT (must be RANGE)" unless ok.
void requireRange(bool ok, double value, const char* option, const char* unit,
                  const std::string& range) {
  if (ok) return;
  std::ostringstream reason;
  reason << "is " << value << " " << unit << " (must be " << range << ")";
  throw LoadError("", 0, std::string("planner ") + option, reason.str());
}

void silenceOmpl() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); });
}

/// The collision world as the planner sees it: kinematics and collision workspaces, the planning
/// time, a count of the states checked and the deadline after which every motion check fails.
struct PlanningWorld {
  PlanningWorld(const Model& m, const CollisionModel& c, double clearanceMargin,
                double sphereOvershoot)
      : model(m),
        collision(c),
        data(m),
        cdata(c),
        spheres(sphereOvershoot > 0.0 ? makeSphereModel(c, sphereOvershoot) : SphereModel{}),
        sdata(spheres, c),
        useSpheres(spheres.usable),
        clearance(clearanceMargin),
        q(m.nq) {}

  const Model& model;
  const CollisionModel& collision;
  Data data;
  CollisionCheckData cdata;
  SphereModel spheres;
  SphereCheckData sdata;
  bool useSpheres;  ///< the sphere model decides what it can (cleared after an exact rejection)
  double clearance;
  double time = 0.0;
  long checks = 0;
  long exactChecks = 0;  ///< checks the sphere model left to the exact one (or all, without it)
  VectorX q;
  /// Atomic: PRM's solution thread reads it while a sampler allocation moves it (lockOmpl).
  std::atomic<Clock::time_point> deadline = Clock::time_point::max();
  bool expired = false;  ///< a check was refused for the deadline

  void setDeadline(Clock::time_point t) {
    deadline = t;
    expired = false;
  }
  /// Moves a set deadline on by `wait`.
  void postpone(Clock::duration wait) {
    if (deadline.load() != Clock::time_point::max()) deadline = deadline.load() + wait;
  }
  bool overdue() const { return Clock::now() >= deadline.load(); }
  /// Checks from now on fail after `seconds` (≤ kMaxPlannerTimeLimit: no clock overflow).
  void startClock(double seconds) { setDeadline(Clock::now() + toDuration(seconds)); }
  static Clock::duration toDuration(double seconds) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  }

  /// The deadline has passed. The clock is read every 32 checks: a check costs ≈ 1–2 µs, so a
  /// time limit is overrun by well under a millisecond while reading it costs < 0.1 %.
  bool pastDeadline() {
    if (!expired && checks % 32 == 0) expired = Clock::now() >= deadline.load();
    return expired;
  }

  int jointOutsideLimits(const double* values) const {
    for (int i = 0; i < model.nq; ++i)
      if (values[i] < model.lowerPosition[i] - kLimitTolerance ||
          values[i] > model.upperPosition[i] + kLimitTolerance)
        return i;
    return -1;
  }

  /// Whether q is within the limits and clear. A state of a motion check (`motion`) also fails
  /// once the deadline has passed, so that a time limit holds at any resolution; a state asked on
  /// its own is always answered truly (SPARS and SPARStwo assert that a state they found valid
  /// still is).
  bool valid(const double* values, bool motion) {
    ++checks;
    if ((motion && pastDeadline()) || jointOutsideLimits(values) >= 0) return false;
    for (int i = 0; i < model.nq; ++i) q[i] = values[i];
    forwardKinematics(model, data, q);
    return !collides(clearance);
  }

  /// Some pair closer than `margin` at q (q within the limits), or the deadline has passed.
  bool closerThan(const VectorX& config, double margin) {
    ++checks;
    if (pastDeadline()) return true;
    forwardKinematics(model, data, config);
    return collides(margin);
  }

  /// Every link at least `margin` from the obstacles and `selfMargin` from the other link of
  /// each self pair at q (q within the limits), as far as a cheap test certifies it: the sphere
  /// model's "free" (its band and its "collision" both answer false), or the exact check at the
  /// larger margin without the spheres; false once the deadline has passed.
  bool certainlyClear(const VectorX& config, double margin, double selfMargin) {
    ++checks;
    if (pastDeadline()) return false;
    forwardKinematics(model, data, config);
    if (!useSpheres) return !collidesExactly(std::max(margin, selfMargin));
    return sphereVerdict(margin, selfMargin) == SphereVerdict::Free;
  }

  /// The final check of a state: the sphere model's "free" certificate, else the exact check (its
  /// band, and its "collision", which the exact check confirms).
  bool finallyClear(const VectorX& config) {
    ++checks;
    forwardKinematics(model, data, config);
    return sphereVerdict(clearance, clearance) == SphereVerdict::Free ||
           !collidesExactly(clearance);
  }

  /// Some pair closer than `margin` at data's configuration: the sphere model's certificate when
  /// it has one (planner/sphere_model.hpp), else the exact check.
  bool collides(double margin) {
    const SphereVerdict verdict = sphereVerdict(margin, margin);
    if (verdict != SphereVerdict::Unknown) return verdict == SphereVerdict::Collision;
    return collidesExactly(margin);
  }

  /// The sphere model's verdict at data's configuration, `margin` to the obstacles and
  /// `selfMargin` between self pairs; unknown without it.
  SphereVerdict sphereVerdict(double margin, double selfMargin) {
    if (!useSpheres) return SphereVerdict::Unknown;
    if (sdata.time != time) placeSphereObstacles(spheres, collision, sdata, time);
    return checkSpheres(spheres, sdata, data, margin, selfMargin);
  }

  /// The exact check at data's configuration.
  bool collidesExactly(double margin) {
    ++exactChecks;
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

/// The straight motion a → b (both within the limits) checked by bisection. It is cut into n
/// pieces of ‖Δq‖₂ ≤ r; a piece is certified when its middle state keeps clearance + D/2 to the
/// obstacles and clearance + D between the links of self pairs, with D = Σ_k ρ_k |Δq_k| over the
/// piece (every robot point stays within D/2 of where it is at the middle, so no distance to a
/// fixed obstacle drops by more than D/2, and none between two links by more than D), as the
/// sphere model certifies it (PlanningWorld::certainlyClear: its band is not sent to the exact
/// check, the piece is halved instead); a piece that does not pass is halved, down to pieces of
/// ‖Δq‖₂ ≤ rf, whose ends are tested for the clearance (each once: the pieces come in order along
/// the motion). Near an obstacle at distance δ the pieces shrink to ~δ/‖ρ‖ only, instead of to rf
/// everywhere within D of it. False also when the world's deadline passes (w.expired tells).
bool verifyMotion(PlanningWorld& w, const VectorX& rho, const VectorX& a, const VectorX& b,
                  double r, double rf) {
  const VectorX delta = b - a;
  const double length = delta.norm(), reach = rho.dot(delta.cwiseAbs());
  const long n = std::max(1L, static_cast<long>(std::ceil(length / r)));
  const auto sample = [&](double s) { return a + delta * s; };
  std::vector<std::pair<double, double>> pieces;  // [s0, s1] fractions of the motion
  for (long k = n; k > 0; --k)
    pieces.emplace_back(static_cast<double>(k - 1) / n, static_cast<double>(k) / n);
  double tested = -1.0;  // the last leaf end tested
  while (!pieces.empty()) {
    const auto [s0, s1] = pieces.back();
    pieces.pop_back();
    const double h = s1 - s0;
    if (h * length <= rf) {
      if ((s0 != tested && w.closerThan(sample(s0), w.clearance)) ||
          w.closerThan(sample(s1), w.clearance))
        return false;
      tested = s1;
      continue;
    }
    const double D = h * reach;
    if (w.certainlyClear(sample(0.5 * (s0 + s1)), w.clearance + 0.5 * D, w.clearance + D)) continue;
    pieces.emplace_back(0.5 * (s0 + s1), s1);
    pieces.emplace_back(s0, 0.5 * (s0 + s1));
  }
  return true;
}

/// Whether every state of the path at spacing ≤ r (‖Δq‖₂) keeps the clearance: certified by the
/// sphere model or passed by the exact check (PlanningWorld::finallyClear), so a state the exact
/// check would reject is never accepted. Not bounded by a deadline: its checks are as many as
/// the search's of the path's motions.
bool pathClear(PlanningWorld& w, const std::vector<VectorX>& path, double r) {
  for (std::size_t k = 0; k < path.size(); ++k) {
    const long n =
        k == 0 ? 0 : std::max(1L, static_cast<long>(std::ceil((path[k] - path[k - 1]).norm() / r)));
    for (long j = k == 0 ? 0 : 1; j <= n; ++j) {
      const double s = n == 0 ? 1.0 : static_cast<double>(j) / static_cast<double>(n);
      if (!w.finallyClear(k == 0 ? path[0] : path[k - 1] + s * (path[k] - path[k - 1])))
        return false;
    }
  }
  return true;
}

/// Motion checks under way on this thread (MotionValidator): the states OMPL's motion validator
/// asks about, as opposed to states asked about on their own.
thread_local int motionChecks = 0;

class ValidityChecker final : public ob::StateValidityChecker {
 public:
  ValidityChecker(const ob::SpaceInformationPtr& si, PlanningWorld& world)
      : ob::StateValidityChecker(si), world_(world) {}
  bool isValid(const ob::State* state) const override {
    return world_.valid(state->as<ob::RealVectorStateSpace::StateType>()->values, motionChecks > 0);
  }

 private:
  PlanningWorld& world_;
};

/// OMPL's discrete motion validator, its state checks marked as those of a motion. A motion a → b
/// cut into n = validSegmentCount(a, b) steps is checked at b, then at its n − 1 interior states
/// coarse to fine — the midpoint, the quarter points, … (bisection order: a collision anywhere
/// is found after few checks) — interpolated straight into one buffer, the first invalid state
/// ending the check. A motion with a last valid state is OMPL's (in order from a).
class MotionValidator final : public ob::DiscreteMotionValidator {
 public:
  MotionValidator(const ob::SpaceInformationPtr& si, PlanningWorld& world)
      : ob::DiscreteMotionValidator(si), world_(world), q_(world.model.nq) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const Scope scope;
    const double* qa = a->as<ob::RealVectorStateSpace::StateType>()->values;
    const double* qb = b->as<ob::RealVectorStateSpace::StateType>()->values;
    if (!world_.valid(qb, true)) {
      ++invalid_;
      return false;
    }
    const int n = static_cast<int>(si_->getStateSpace()->validSegmentCount(a, b));
    // Intervals [lo, hi] of interior states still to check, first in first out.
    intervals_.assign(1, {1, n - 1});
    for (std::size_t next = 0; next < intervals_.size(); ++next) {
      const auto [lo, hi] = intervals_[next];
      if (lo > hi) continue;
      const int mid = lo + (hi - lo) / 2;
      const double s = static_cast<double>(mid) / n;
      for (int i = 0; i < world_.model.nq; ++i) q_[i] = qa[i] + s * (qb[i] - qa[i]);
      if (!world_.valid(q_.data(), true)) {
        ++invalid_;
        return false;
      }
      intervals_.push_back({lo, mid - 1});
      intervals_.push_back({mid + 1, hi});
    }
    ++valid_;
    return true;
  }
  bool checkMotion(const ob::State* a, const ob::State* b,
                   std::pair<ob::State*, double>& lastValid) const override {
    const Scope scope;
    return ob::DiscreteMotionValidator::checkMotion(a, b, lastValid);
  }

 private:
  PlanningWorld& world_;
  mutable std::vector<double> q_;                       ///< the state being checked
  mutable std::vector<std::pair<int, int>> intervals_;  ///< the bisection's queue
  struct Scope {
    Scope() { ++motionChecks; }
    ~Scope() { --motionChecks; }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;
  };
};

double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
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
  // Written so that NaN fails every test.
  const auto duration = [](double t) { return t > 0.0 && t <= kMaxPlannerTimeLimit; };
  const auto resolution = [](double r) { return r >= kMinPlannerResolution && std::isfinite(r); };
  std::ostringstream maxTime, minResolution;
  maxTime << "in (0, " << kMaxPlannerTimeLimit << "] s";
  minResolution << "finite and ≥ " << kMinPlannerResolution << " rad";
  const PlannerOptions& o = options;
  requireRange(duration(o.timeLimit), o.timeLimit, "time limit", "s", maxTime.str());
  requireRange(o.clearance >= 0.0 && std::isfinite(o.clearance), o.clearance, "clearance", "m",
               "finite and ≥ 0 m");
  requireRange(resolution(o.resolution), o.resolution, "resolution", "rad", minResolution.str());
  requireRange(o.verifyResolution == 0.0 || resolution(o.verifyResolution), o.verifyResolution,
               "verification resolution", "rad", "0 (none) or " + minResolution.str());
  requireRange(o.range == 0.0 || (o.range > 0.0 && std::isfinite(o.range)), o.range, "range", "rad",
               "0 (OMPL's default) or positive and finite");
  requireRange(
      o.sphereOvershoot == 0.0 || (o.sphereOvershoot > 0.0 && std::isfinite(o.sphereOvershoot)),
      o.sphereOvershoot, "sphere overshoot", "m", "0 (exact check only) or positive and finite");
  requireRange(duration(o.simplifyTimeLimit), o.simplifyTimeLimit, "simplification time limit", "s",
               maxTime.str());
}

struct JointSpacePlanner::Impl {
  Impl(const Model& m, const CollisionModel& c, PlannerOptions o)
      : model(m), options(std::move(o)), world(m, c, options.clearance, options.sphereOvershoot) {}

  const Model& model;
  PlannerOptions options;
  PlanningWorld world;
  const NamedPlanner* planner = nullptr;
  std::shared_ptr<ob::RealVectorStateSpace> space;
  VectorX rho;                       ///< reachBound
  std::mt19937 seeds;                ///< the seeds of the current search's RNGs, from options.seed
  Clock::time_point searchDeadline;  ///< of the searches of one plan(), waits for the lock added

  /// Space information whose motion validator checks at spacing ≤ resolution [rad].
  ob::SpaceInformationPtr makeSpaceInformation(double resolution) {
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(std::make_shared<ValidityChecker>(si, world));
    si->setMotionValidator(std::make_shared<MotionValidator>(si, world));
    // OMPL's resolution is a fraction of the space's extent (its L2 diameter), in (0, 1): at
    // most 0.5, so a coarser resolution checks a motion at its ends and middle.
    si->setStateValidityCheckingResolution(std::min(0.5, resolution / space->getMaximumExtent()));
    si->setup();
    return si;
  }

  void setState(ob::State* state, const VectorX& q) const {
    for (int i = 0; i < model.nq; ++i)
      state->as<ob::RealVectorStateSpace::StateType>()->values[i] = q[i];
  }
  /// One OMPL query at planning resolution r, the search until searchDeadline, the simplification
  /// within options.simplifyTimeLimit (whose clock runs on for the verification): the simplified
  /// path in `path` (empty when none), OMPL's status returned; times added to result, and
  /// result.reproducible cleared when a time limit may have cut the search or the simplification.
  std::string search(const VectorX& start, const std::vector<const VectorX*>& goals, double r,
                     PlanResult& result, std::vector<VectorX>& path) {
    seeds.seed(options.seed > 0 ? options.seed : std::random_device{}());
    std::unique_lock<std::recursive_mutex> lock;
    searchDeadline += lockOmpl(lock);
    if (planner->seeding == Seeding::Serialized && options.seed > 0)
      ompl::RNG::setSeed(options.seed);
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
    const ob::PlannerPtr p = planner->make(si, seeds());
    // RRTConnect's trees stay small at this range (a few hundred states on MotionBenchMaker):
    // a linear scan answers their nearest-neighbour queries faster than OMPL's default GNAT
    // (median plan CPU 2.23 → 2.09 ms, the same paths: both are exact).
    if (auto* rrtc = dynamic_cast<og::RRTConnect*>(p.get()))
      rrtc->setNearestNeighbors<ompl::NearestNeighborsLinear>();
    if (options.range > 0.0 && p->params().hasParam("range"))
      p->params().setParam("range", std::to_string(options.range));
    p->setProblemDefinition(pdef);
    p->setup();
    std::optional<SeededSimplifier> simplifier;
    if (options.simplify) simplifier.emplace(si, seeds());
    if (planner->seeding != Seeding::Serialized) lock.unlock();

    // One deadline for the planner's termination condition and for every state check. (A
    // condition of its own for each phase: RRTstar and RRTXstatic terminate() theirs.)
    PlanningWorld& w = world;
    const auto tSearch = Clock::now();
    w.setDeadline(searchDeadline);
    const ob::PlannerStatus status =
        p->solve(ob::PlannerTerminationCondition([&w] { return w.overdue(); }));
    result.planningTime += secondsSince(tSearch);
    searchDeadline = w.deadline;  // moved on by the sampler allocations' waits
    if (w.expired || w.overdue()) result.reproducible = false;
    if (lock.owns_lock()) lock.unlock();
    if (status != ob::PlannerStatus::EXACT_SOLUTION) return status.asString();

    og::PathGeometric& solution = *pdef->getSolutionPath()->as<og::PathGeometric>();
    w.startClock(options.simplifyTimeLimit);
    const ob::PlannerTerminationCondition ptc([&w] { return w.overdue(); });
    if (simplifier) {
      const auto tSimplify = Clock::now();
      if (options.smooth) {
        simplifier->simplify(solution, ptc);
      } else {
        // OMPL's simplify() without its B-spline pass: random vertex shortcuts, then shortcuts
        // between points inside segments, each repeated while it shortens the path (at most 5×).
        bool shorter = true;
        for (int k = 0; k < 5 && shorter && !ptc.eval(); ++k)
          shorter = simplifier->reduceVertices(solution);
        if (!ptc.eval()) simplifier->collapseCloseVertices(solution);
        shorter = true;
        for (int k = 0; k < 5 && shorter && !ptc.eval(); ++k)
          shorter = simplifier->shortcutPath(solution);
      }
      result.simplifyTime += secondsSince(tSimplify);
      if (w.expired || w.overdue()) result.reproducible = false;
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
  I.planner = findPlanner(I.options.algorithm);
  ob::RealVectorBounds bounds(model.nq);
  for (int i = 0; i < model.nq; ++i) {
    bounds.setLow(i, model.lowerPosition[i]);
    bounds.setHigh(i, model.upperPosition[i]);
  }
  const std::lock_guard<std::recursive_mutex> lock(omplSeedMutex());  // setBounds: a projection
  I.space = std::make_shared<ob::RealVectorStateSpace>(model.nq);
  I.space->setBounds(bounds);
  // Every sampler of a search (the planner's, its valid-state samplers', the path repair's) is
  // made here, in an order fixed by the search, with the next seed of the search's sequence.
  I.space->setStateSamplerAllocator([&I](const ob::StateSpace* space) -> ob::StateSamplerPtr {
    std::unique_lock<std::recursive_mutex> samplerLock;
    I.world.postpone(lockOmpl(samplerLock));
    return std::make_shared<SeededSampler>(space, I.seeds());
  });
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
  const long n = std::max(1L, static_cast<long>(std::ceil((b - a).norm() / step)));
  w.time = time;
  w.startClock(impl_->options.timeLimit);
  VectorX q(a.size());
  for (long k = 0; k <= n; ++k) {
    q = a + (b - a) * (static_cast<double>(k) / static_cast<double>(n));
    if (!w.valid(q.data(), true)) return false;
  }
  return true;
}

PlanResult JointSpacePlanner::plan(const VectorX& start, const VectorX& goal, double time) {
  return plan(start, std::vector<VectorX>{goal}, time);
}

PlanResult JointSpacePlanner::plan(const VectorX& start, const std::vector<VectorX>& goals,
                                   double time) {
  const auto t0 = Clock::now();
  const double cpu0 = threadCpuSeconds();
  Impl& I = *impl_;
  PlanningWorld& w = I.world;
  w.checks = 0;
  w.exactChecks = 0;
  w.useSpheres = w.spheres.usable;
  w.time = time;
  PlanResult result;
  auto finish = [&](std::string status) {
    result.status = std::move(status);
    result.statesChecked = w.checks;
    result.exactChecks = w.exactChecks;
    result.totalTime = secondsSince(t0);
    result.cpuTime = threadCpuSeconds() - cpu0;
    return result;
  };

  const StateCheck startCheck = checkState(start, time);  // the exact check, for its reason
  ++w.checks;
  ++w.exactChecks;
  if (!startCheck.valid) return finish("invalid start: " + startCheck.reason);
  std::vector<const VectorX*> validGoals;
  std::string goalReason = "no goal given";
  for (const VectorX& g : goals) {
    const StateCheck c = checkState(g, time);
    ++w.checks;
    ++w.exactChecks;
    if (c.valid)
      validGoals.push_back(&g);
    else
      goalReason = c.reason;
  }
  if (validGoals.empty()) return finish("invalid goal: " + goalReason);

  // Attempts at the planning resolution, halved after each path that fails the verification,
  // until one passes or the resolution reaches the verification's (whose own check then
  // suffices), all within the time limit; each path's verification within the simplification's.
  result.reproducible = I.options.seed > 0 && I.planner->seeding != Seeding::Threaded;
  I.searchDeadline = Clock::now() + PlanningWorld::toDuration(I.options.timeLimit);
  const double rf = I.options.verifyResolution;
  for (double r = I.options.resolution;; r /= 2.0) {
    ++result.attempts;
    result.resolution = r;
    if (Clock::now() >= I.searchDeadline) {
      result.reproducible = false;
      return finish("Timeout");
    }
    std::vector<VectorX> path;
    const std::string status = I.search(start, validGoals, r, result, path);
    if (path.empty()) return finish(status);
    const bool last = rf <= 0.0 || r <= rf;
    bool verified = true;
    for (std::size_t k = 1; k < path.size() && verified && !last; ++k)
      verified = verifyMotion(w, I.rho, path[k - 1], path[k], r, rf);
    if (!last && w.expired) {
      result.reproducible = false;
      return finish("Timeout (verification)");
    }
    // The exact model has the last word on every state of the path at the planning resolution
    // that the sphere model does not certify free (its verdicts are certificates and the search
    // checked these states, so this should never reject; when it does, the remaining searches
    // use the exact check alone).
    if (verified && !pathClear(w, path, r)) {
      ++result.exactRejections;
      w.useSpheres = false;
      verified = false;
    }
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
