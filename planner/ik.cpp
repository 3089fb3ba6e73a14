// Damped-least-squares inverse kinematics from several seeds (see ik.hpp for the update).
#include "planner/ik.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <random>

#include "core/jacobian.hpp"
#include "core/kinematics.hpp"

namespace cosmos {

bool solveIk(const Model& model, Data& data, int frame, const SE3& target, VectorX& q,
             const IkOptions& options) {
  const int rows = options.orientation ? 6 : 3;
  Matrix6X J(6, model.nv);
  Vector6 e = Vector6::Zero();
  const double lambda2 = options.damping * options.damping;
  for (int it = 0; it <= options.maxIterations; ++it) {
    computeFrameJacobian(model, data, q, frame, J);
    const SE3 X = framePlacement(model, data, frame);
    e.head<3>() = target.p - X.p;
    // θ u of R_d Rᵀ: the rotation, in world coordinates, that takes the frame to the target.
    const Eigen::AngleAxisd rotation(target.R * X.R.transpose());
    e.tail<3>() = rotation.angle() * rotation.axis();
    const bool converged =
        e.head<3>().norm() <= options.positionTolerance &&
        (!options.orientation || e.tail<3>().norm() <= options.orientationTolerance);
    if (converged) return true;
    if (it == options.maxIterations) break;
    const auto Jr = J.topRows(rows);
    MatrixX A = Jr * Jr.transpose();
    A.diagonal().array() += lambda2;
    VectorX dq = Jr.transpose() * A.ldlt().solve(e.head(rows));
    const double norm = dq.norm();
    if (norm > options.maxStep) dq *= options.maxStep / norm;
    q = (q + dq).cwiseMax(model.lowerPosition).cwiseMin(model.upperPosition);
  }
  return false;
}

namespace {

// Seed `attempt` of a multi-start search: qInit first, then uniform within the joint limits.
void seedConfiguration(const Model& model, const VectorX& qInit, int attempt, std::mt19937& rng,
                       VectorX& q) {
  q = qInit;
  if (attempt == 0) return;
  for (int i = 0; i < model.nq; ++i)
    q[i] =
        std::uniform_real_distribution<double>(model.lowerPosition[i], model.upperPosition[i])(rng);
}

}  // namespace

std::vector<VectorX> ikSolutions(const Model& model, int frame, const SE3& target,
                                 const VectorX& qInit, const IkOptions& options) {
  Data data(model);
  std::mt19937 rng(options.seed);
  std::vector<VectorX> solutions;
  VectorX q;
  for (int attempt = 0; attempt < options.attempts; ++attempt) {
    seedConfiguration(model, qInit, attempt, rng, q);
    if (!solveIk(model, data, frame, target, q, options)) continue;
    const bool known = std::any_of(solutions.begin(), solutions.end(), [&](const VectorX& s) {
      return (s - q).cwiseAbs().maxCoeff() < options.distinct;
    });
    if (!known) solutions.push_back(q);
  }
  std::sort(solutions.begin(), solutions.end(), [&](const VectorX& a, const VectorX& b) {
    return (a - qInit).norm() < (b - qInit).norm();
  });
  return solutions;
}

std::vector<VectorX> validIkSolutions(JointSpacePlanner& planner, const Model& model, int frame,
                                      const SE3& target, const VectorX& qInit,
                                      const IkOptions& options, double time, int rounds) {
  std::vector<VectorX> first;
  IkOptions o = options;
  for (int round = 0; round < rounds; ++round) {
    o.seed = options.seed + static_cast<std::uint32_t>(round) * 7919u;  // another seed stream
    std::vector<VectorX> solutions = ikSolutions(model, frame, target, qInit, o);
    std::vector<VectorX> valid;
    for (const VectorX& q : solutions)
      if (planner.checkState(q, time).valid) valid.push_back(q);
    if (!valid.empty()) return valid;
    if (round == 0) first = std::move(solutions);
  }
  return first;
}

IkReach ikReach(const Model& model, int frame, const SE3& target, const VectorX& qInit,
                const IkOptions& options) {
  Data data(model);
  std::mt19937 rng(options.seed);
  IkReach best;
  VectorX q;
  for (int attempt = 0; attempt < options.attempts && !best.converged; ++attempt) {
    seedConfiguration(model, qInit, attempt, rng, q);
    best.converged = solveIk(model, data, frame, target, q, options);
    forwardKinematics(model, data, q);
    const SE3 X = framePlacement(model, data, frame);
    const double position = (target.p - X.p).norm();
    const double orientation = Eigen::AngleAxisd(target.R * X.R.transpose()).angle();
    if (best.converged || position < best.positionError) {
      best.positionError = position;
      best.orientationError = orientation;
      best.q = q;
    }
  }
  return best;
}

PlanResult planToPose(JointSpacePlanner& planner, const Model& model, const VectorX& start,
                      int frame, const SE3& target, const IkOptions& options, double time) {
  const std::vector<VectorX> goals =
      validIkSolutions(planner, model, frame, target, start, options, time);
  if (goals.empty()) {
    PlanResult result;
    result.status = "no IK solution";
    return result;
  }
  return planner.plan(start, goals, time);
}

}  // namespace cosmos
