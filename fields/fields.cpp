// The field stage of the step (fields.hpp): FIRAS repulsion of every active proximity mapped to
// joint torques through the link point's Jacobian or its operational-space inertia, optional
// direction-aware damping, self-collision pairs, and the joint-limit barrier.
#include "fields/fields.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/jacobian.hpp"
#include "core/minverse.hpp"

namespace cosmos {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// The barrier of an obstacle: its override if it has one (a scan: overrides are few).
const Barrier& obstacleBarrier(const FieldOptions& options, int obstacle) {
  for (const ObstacleBarrier& o : options.obstacleOverrides)
    if (o.obstacle == obstacle) return o.barrier;
  return options.obstacle;
}

/// The barrier compressed to range r ≤ ρ0 (addGoalRanges): f_r(ρ) = f(ρ ρ0 / r),
/// U_r(ρ) = (r / ρ0) U(ρ ρ0 / r); r ≥ ρ0 is the barrier itself, r = 0 no barrier. Its slope
/// is limited to stiffnessMax (the barrier's own to stiffnessMax r / ρ0, since df_r/dρ =
/// (ρ0 / r) f'(ρ ρ0 / r)).
BarrierValue compressedBarrier(const Barrier& barrier, double rho, double range,
                               double stiffnessMax = kInfinity) {
  if (range >= barrier.rho0()) return barrier.evaluate(rho, stiffnessMax);
  if (!(range > 0.0)) return {};
  const double compression = barrier.rho0() / range;
  BarrierValue b = barrier.evaluate(rho * compression, stiffnessMax / compression);
  b.potential /= compression;
  return b;
}

/// Whether the sampled loop's bound is on (FieldOptions::servoPeriod, stiffnessBound).
bool bounded(const FieldOptions& options) {
  return options.servoPeriod > 0.0 && options.stiffnessBound > 0.0;
}

/// A proximity computeFields can use: finite distance and points, a unit normal.
bool usable(const Proximity& p) {
  if (!std::isfinite(p.distance) || !p.pointOnLink.allFinite() || !p.pointOnOther.allFinite() ||
      !p.otherVelocity.allFinite() || !p.normal.allFinite())
    return false;
  constexpr double kUnitTolerance = 1e-6;  // collision/ normalises: anything else is corrupt
  return std::abs(p.normal.squaredNorm() - 1.0) < kUnitTolerance;
}

}  // namespace

FieldData::FieldData(const Model& model, const CollisionModel& cmodel,
                     const OperationalSpaceOptions& singular)
    : tau(VectorX::Zero(model.nv)),
      forces(cmodel.geometries.size() * cmodel.obstacles.size() + cmodel.selfPairs.size()),
      Ja(Matrix6X::Zero(6, model.nv)),
      Jb(Matrix6X::Zero(6, model.nv)),
      Jrel(Matrix3X::Zero(3, model.nv)),
      MinvJt(MatrixX::Zero(model.nv, 3)),
      Jn(VectorX::Zero(model.nv)),
      MinvJn(VectorX::Zero(model.nv)),
      LambdaInv(TaskMatrix::Zero(3, 3)),
      Lambda(TaskMatrix::Zero(3, 3)),
      lambdaInverse(3, singular),
      dynamics(model) {
  normalJacobians.setZero(model.nv, static_cast<Eigen::Index>(forces.size()));
  inverseInertiaNormals.setZero(model.nv, static_cast<Eigen::Index>(forces.size()));
  status.bodyDistance.assign(model.nbodies, kInfinity);
  pairRange.assign(cmodel.geometries.size() * cmodel.obstacles.size(), kInfinity);
  lowerRange.assign(model.nq, kInfinity);
  upperRange.assign(model.nq, kInfinity);
}

void addGoalRanges(const CollisionModel& cmodel, const CollisionData& atGoal,
                   const FieldOptions& options, double fraction, FieldData& fieldData) {
  constexpr double kMinRange = 1e-3;  // [m]
  const std::size_t nobstacles = cmodel.obstacles.size();
  for (int k = 0; k < atGoal.count; ++k) {
    const Proximity& p = atGoal.proximities[k];
    // A moving obstacle keeps its barrier: where it is at the goal says nothing of later.
    if (p.obstacle < 0 || !std::isfinite(p.distance) ||
        cmodel.obstacles[p.obstacle].motion.moving())
      continue;
    const double rho0 = obstacleBarrier(options, p.obstacle).rho0();
    const double range = std::max(fraction * p.distance, kMinRange);
    if (range >= rho0) continue;
    double& r = fieldData.pairRange[static_cast<std::size_t>(p.geometry) * nobstacles +
                                    static_cast<std::size_t>(p.obstacle)];
    r = std::min(r, range);
  }
}

void addGoalJointRanges(const Model& model, const VectorX& goal, const FieldOptions& options,
                        double fraction, FieldData& fieldData) {
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.jointType[i] == JointType::Floating) continue;
    const Barrier& barrier =
        model.jointType[i] == JointType::Revolute ? options.jointRevolute : options.jointPrismatic;
    const int iq = model.idxQ[i];
    // A goal on its limit (closer than ρ0 / 100: 1 mrad for the default revolute barrier) leaves
    // no barrier on that side, not even past the limit, where the arm may overshoot it.
    auto range = [&](double d) { return d < 0.01 * barrier.rho0() ? 0.0 : fraction * d; };
    const double lower = range(goal[iq] - model.lowerPosition[iq]);
    const double upper = range(model.upperPosition[iq] - goal[iq]);
    if (lower < barrier.rho0())
      fieldData.lowerRange[iq] = std::min(fieldData.lowerRange[iq], lower);
    if (upper < barrier.rho0())
      fieldData.upperRange[iq] = std::min(fieldData.upperRange[iq], upper);
  }
}

void clearGoalRanges(FieldData& fieldData) {
  std::fill(fieldData.pairRange.begin(), fieldData.pairRange.end(), kInfinity);
  std::fill(fieldData.lowerRange.begin(), fieldData.lowerRange.end(), kInfinity);
  std::fill(fieldData.upperRange.begin(), fieldData.upperRange.end(), kInfinity);
}

void checkFieldOptions(const FieldOptions& options, const CollisionModel& cmodel) {
  const int n = static_cast<int>(cmodel.obstacles.size());
  for (std::size_t k = 0; k < options.obstacleOverrides.size(); ++k) {
    const int o = options.obstacleOverrides[k].obstacle;
    const std::string element = "field override " + std::to_string(k);
    if (o < 0 || o >= n)
      throw LoadError({}, 0, element,
                      "no obstacle with index " + std::to_string(o) + " (the world has " +
                          std::to_string(n) + ")");
    for (std::size_t j = 0; j < k; ++j)
      if (options.obstacleOverrides[j].obstacle == o)
        throw LoadError({}, 0, element,
                        "obstacle '" + cmodel.obstacles[o].name + "' already has an override",
                        "give each obstacle one barrier");
  }
  if (!std::isfinite(options.decoupledForceMax) || options.decoupledForceMax <= 0.0)
    throw LoadError({}, 0, "field options", "decoupledForceMax must be finite and > 0");
  if (!std::isfinite(options.dampingGain) || options.dampingGain < 0.0)
    throw LoadError({}, 0, "field options", "dampingGain must be finite and ≥ 0");
  if (!std::isfinite(options.servoPeriod) || options.servoPeriod < 0.0)
    throw LoadError({}, 0, "field options", "servoPeriod must be finite and ≥ 0");
  if (!std::isfinite(options.stiffnessBound) || options.stiffnessBound < 0.0)
    throw LoadError({}, 0, "field options", "stiffnessBound must be finite and ≥ 0");
  if (!(options.yieldShare >= 0.0 && options.yieldShare < 1.0))
    throw LoadError({}, 0, "field options", "yieldShare must be in [0, 1)",
                    "the barrier needs a share of its cap to brake the point's own motion");
}

double proximityRange(const FieldOptions& options) {
  double range = options.obstacle.rho0();
  for (const ObstacleBarrier& o : options.obstacleOverrides)
    range = std::max(range, o.barrier.rho0());
  if (options.selfCollision) range = std::max(range, options.self.rho0());
  return range;
}

namespace {

const Barrier& jointBarrier(const Model& model, const FieldOptions& options, int body) {
  return model.jointType[body] == JointType::Revolute ? options.jointRevolute
                                                      : options.jointPrismatic;
}

double rangeOf(std::span<const double> ranges, int iq) {
  return ranges.empty() ? kInfinity : ranges[iq];
}

// Whether some joint-limit barrier acts at q (compressed to range r, a barrier acts below
// min(ρ0, r)): only then does the joint-limit field need M⁻¹ for the stiffness bound.
bool jointLimitActive(const Model& model, const FieldOptions& options, const VectorX& q,
                      std::span<const double> lowerRange, std::span<const double> upperRange) {
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.jointType[i] == JointType::Floating) continue;
    const double rho0 = jointBarrier(model, options, i).rho0();
    const int iq = model.idxQ[i];
    if (q[iq] - model.lowerPosition[iq] < std::min(rho0, rangeOf(lowerRange, iq)) ||
        model.upperPosition[iq] - q[iq] < std::min(rho0, rangeOf(upperRange, iq)))
      return true;
  }
  return false;
}

}  // namespace

double addJointLimitField(const Model& model, const FieldOptions& options, const VectorX& q,
                          VectorX& tau, int& active, std::span<const double> lowerRange,
                          std::span<const double> upperRange, const MatrixX* Minv) {
  double energy = 0.0;
  active = 0;
  const double T = options.servoPeriod;
  const bool limit = Minv != nullptr && bounded(options);
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.jointType[i] == JointType::Floating) continue;
    const Barrier& barrier = jointBarrier(model, options, i);
    const int iq = model.idxQ[i];
    // ρ = q − q_lower pushes q up, ρ = q_upper − q pushes it down; an infinite limit gives ρ = ∞.
    const double rLower = rangeOf(lowerRange, iq);
    const double rUpper = rangeOf(upperRange, iq);
    const int iv = model.idxV[i];
    // k_max = κ m_i / T² with m_i = 1 / (M⁻¹)_ii, the joint's effective inertia.
    const double kMax = limit ? options.stiffnessBound / (T * T * (*Minv)(iv, iv)) : kInfinity;
    const BarrierValue lower =
        compressedBarrier(barrier, q[iq] - model.lowerPosition[iq], rLower, kMax);
    const BarrierValue upper =
        compressedBarrier(barrier, model.upperPosition[iq] - q[iq], rUpper, kMax);
    tau[iv] += lower.force - upper.force;
    energy += lower.potential + upper.potential;
    active += (lower.active ? 1 : 0) + (upper.active ? 1 : 0);
  }
  return energy;
}

FieldResult computeFields(const Model& model, const Data& robotData, const CollisionModel& cmodel,
                          const CollisionData& cdata, const FieldOptions& options,
                          FieldData& fieldData, const VectorX& q, const VectorX& v,
                          const MatrixX* Minv) {
  FieldData& fd = fieldData;
  FieldStatus& s = fd.status;
  s.obstacleEnergy = s.selfEnergy = s.jointLimitEnergy = 0.0;
  s.minDistance = s.minSelfDistance = kInfinity;
  std::fill(s.bodyDistance.begin(), s.bodyDistance.end(), kInfinity);
  s.activePairs = s.saturatedPairs = s.limitedPairs = s.penetratingPairs = 0;
  s.activeJointLimits = 0;
  s.nonFiniteProximities = 0;
  fd.tau.setZero();
  if (!q.allFinite() || !v.allFinite()) return FieldResult::NonFinite;
  const bool decoupled = options.mapping == FieldMapping::Decoupled;
  const bool limit = bounded(options);
  const double T = options.servoPeriod;
  // M⁻¹(q): the caller's, or computed once when a pair or the joint limits first need it.
  auto inverseInertia = [&]() -> const MatrixX& {
    if (Minv == nullptr) {
      Minv = &computeMinverse(model, fd.dynamics, q);
    }
    return *Minv;
  };

  for (int k = 0; k < cdata.count; ++k) {
    const Proximity& p = cdata.proximities[k];
    if (!usable(p)) {
      ++s.nonFiniteProximities;
      continue;
    }
    const bool self = p.obstacle < 0;
    const int otherBody = self ? cmodel.geometries[p.otherGeometry].body : -1;
    double& bodyMin = s.bodyDistance[p.body];
    bodyMin = std::min(bodyMin, p.distance);
    if (self) {
      s.minSelfDistance = std::min(s.minSelfDistance, p.distance);
      s.bodyDistance[otherBody] = std::min(s.bodyDistance[otherBody], p.distance);
      if (!options.selfCollision) continue;
    } else {
      s.minDistance = std::min(s.minDistance, p.distance);
    }
    const Barrier& barrier = self ? options.self : obstacleBarrier(options, p.obstacle);
    const double range =
        self ? barrier.rho0()
             : fd.pairRange[static_cast<std::size_t>(p.geometry) * cmodel.obstacles.size() +
                            static_cast<std::size_t>(p.obstacle)];
    // A pair whose barrier is off (range 0: a force goal's intended contact) is no penetration.
    if (p.distance <= 0.0 && range > 0.0) ++s.penetratingPairs;
    if (!(range > 0.0) || !barrier.evaluate(p.distance).active) continue;

    // J_rel: the linear Jacobian of the link point, minus the other link point's for a self pair.
    bodyPointJacobian(model, robotData, p.body, p.pointOnLink, fd.Ja);
    fd.Jrel = fd.Ja.topRows<3>();
    if (self) {
      bodyPointJacobian(model, robotData, otherBody, p.pointOnOther, fd.Jb);
      fd.Jrel -= fd.Jb.topRows<3>();
    }
    fd.Jn.noalias() = fd.Jrel.transpose() * p.normal;
    const double rhoDot = p.normal.dot(fd.Jrel * v - p.otherVelocity);  // ρ̇ = n·(v_p − v_o)
    // 1 / m_eff = nᵀ J M⁻¹ Jᵀ n, the point's effective mass along n (1 under the decoupled
    // mapping, whose F* is an acceleration; 0: a point the joints cannot move along n).
    double inverseMass = 1.0;
    if (!decoupled) {
      fd.MinvJn.noalias() = inverseInertia() * fd.Jn;
      inverseMass = fd.Jn.dot(fd.MinvJn);
    }

    // Braking look-ahead: a point approaching at u = −ρ̇ needs s = m_eff u² / (2 (1 − σ) F_max)
    // to stop on the share of the cap the law leaves the barrier (barrier_yield.hpp), so the
    // barrier is taken at ρ − s. A barrier compressed to a millimetre (goal-consistent ranges
    // along a route through clutter) otherwise first acts when the point is a tick or two from
    // contact, and a link at 0.15 m/s went 0.05 mm in; at rest (s = 0) nothing changes, so the
    // goal is still the equilibrium and f = −dU/dρ.
    const double approach = std::max(0.0, -rhoDot);
    const double brake = (1.0 - options.yieldShare) * barrier.forceMax();
    const double lookahead =
        inverseMass > 0.0 ? approach * approach / (2.0 * inverseMass * brake) : 0.0;

    // The loop's bound: slope ≤ κ m_eff / T², damping gain ≤ 2 √κ m_eff / T.
    double stiffnessMax = kInfinity, dampingGain = options.dampingGain;
    if (limit && inverseMass > 0.0) {
      stiffnessMax = options.stiffnessBound / (inverseMass * T * T);
      dampingGain =
          std::min(dampingGain, 2.0 * std::sqrt(options.stiffnessBound) / (inverseMass * T));
    }
    const BarrierValue b = compressedBarrier(barrier, p.distance - lookahead, range, stiffnessMax);
    if (!b.active) continue;
    fd.normalJacobians.col(s.activePairs) = fd.Jn;
    if (decoupled) fd.MinvJn.noalias() = inverseInertia() * fd.Jn;  // for barrier_yield.hpp
    fd.inverseInertiaNormals.col(s.activePairs) = fd.MinvJn;

    // Direction-aware damping: F_d = −k_d a(ρ) min(0, ρ̇) n, capped at F_max.
    double damping = 0.0;
    if (options.damping) {
      // 0 beyond the range (a pair active by its look-ahead alone).
      const double a =
          std::max(0.0, 1.0 - std::max(p.distance, 0.0) / std::min(range, barrier.rho0()));
      damping = std::min(barrier.forceMax(), dampingGain * a * a * approach);
    }

    Vector3 force = (b.force + damping) * p.normal;  // F (Jacobian) or F* (decoupled)
    if (decoupled) {
      // Λ_p = (J_p M⁻¹ J_pᵀ)⁻¹ (khatib (27) for the point), singular directions dropped.
      fd.MinvJt.noalias() = inverseInertia() * fd.Jrel.transpose();
      fd.LambdaInv.noalias() = fd.Jrel * fd.MinvJt;
      fd.lambdaInverse.compute(fd.Jrel, fd.LambdaInv, fd.Lambda);
      force = fd.Lambda * force;
      const double norm = force.norm();
      if (norm > options.decoupledForceMax) force *= options.decoupledForceMax / norm;
    }
    fd.tau.noalias() += fd.Jrel.transpose() * force;  // Γ = J_pᵀ F (− J_bᵀ F for a self pair)

    PairField& out = fd.forces[s.activePairs++];
    out.proximity = k;
    out.geometry = p.geometry;
    out.body = p.body;
    out.obstacle = p.obstacle;
    out.otherGeometry = p.otherGeometry;
    out.otherBody = otherBody;
    out.distance = p.distance;
    out.point = p.pointOnLink;
    out.normal = p.normal;
    out.potential = b.potential;
    out.barrierForce = b.force;
    out.forceMax = barrier.forceMax();
    out.dampingForce = damping;
    out.force = force;
    out.saturated = b.saturated;
    out.limited = b.limited;
    if (b.saturated) ++s.saturatedPairs;
    if (b.limited) ++s.limitedPairs;
    (self ? s.selfEnergy : s.obstacleEnergy) += b.potential;
  }

  if (options.jointLimits) {
    // M⁻¹ only when a joint-limit barrier acts (computed otherwise at every tick between
    // coefficient ticks for nothing).
    const bool needMass =
        limit && jointLimitActive(model, options, q, fd.lowerRange, fd.upperRange);
    s.jointLimitEnergy =
        addJointLimitField(model, options, q, fd.tau, s.activeJointLimits, fd.lowerRange,
                           fd.upperRange, needMass ? &inverseInertia() : nullptr);
  }
  s.energy = s.obstacleEnergy + s.selfEnergy + s.jointLimitEnergy;

  if (!fd.tau.allFinite()) {
    fd.tau.setZero();
    return FieldResult::NonFinite;
  }
  if (s.nonFiniteProximities > 0) return FieldResult::NonFinite;
  if (s.penetratingPairs > 0) return FieldResult::Penetration;
  if (s.saturatedPairs > 0) return FieldResult::Saturated;
  return FieldResult::Ok;
}

}  // namespace cosmos
