// A controller of several operational points at once, with the null space for posture (the
// three-point setup of abiko §VII: right hand, head orientation, base orientation).
//
// With the stacked quantities of core/operational_points.hpp (abiko (8-11)) and, per point, the
// reference acceleration ẍ_r of nakanishi (77-79):
//   Γ = J_τᵀ (Λ ẍ_r + μ + p) + Nᵀ Γ₀,   Γ₀ = A (−K_q,d q̇ − K_w (q − q_rest))
// over the actuated DOFs, A their inertia: M, or H* for a free-floating base (khatib (34-38) with
// the cost of nakanishi (9); the posture stiffness on the 1-DOF joints, the damping on every
// actuated DOF). Weighting by A keeps the posture loop's bandwidth the same on every joint: a plain
// torque damping would be far too stiff for the space robot's light wrists at a 1 ms servo. A
// free-floating base gets no torque: its entries of Γ are zero and the joints' torques come through
// J*_m. Dynamic coefficients are evaluated at every call.
#pragma once

#include <vector>

#include "core/controller.hpp"
#include "core/operational_points.hpp"
#include "core/task.hpp"

namespace cosmos {

/// One commanded operational point.
struct PointTask {
  int frame = 0;
  TaskType type = TaskType::Pose;
  TaskGains gains;
};

class MultiPointController {
 public:
  /// qRest: the posture (size nq); Kw, Kqd: posture stiffness [1/s²] and damping [1/s].
  /// Throws std::invalid_argument as OperationalPoints does, and for a qRest of another size.
  MultiPointController(const Model& model, const std::vector<PointTask>& tasks, BaseMode base,
                       const VectorX& qRest, double Kw, double Kqd,
                       const OperationalSpaceOptions& options = {});

  /// Joint torques τ (size nv) at the measured (q, v) toward one reference per task (world frame,
  /// references.size() == the number of tasks). Allocates nothing.
  ControlStatus computeTorque(const VectorX& q, const VectorX& v,
                              const std::vector<TaskReference>& references, VectorX& tau);

  /// Adds Nᵀ Γ_f to τ (its actuated DOFs) for joint torques Γ_f (size nv; a free-floating base's
  /// entries are dropped) of lower priority than every task, e.g. the fields': with N of the last
  /// computeTorque they move no operational point (abiko (8, 11), core/operational_points.hpp).
  /// Allocates nothing.
  void addNullSpaceTorque(const VectorX& extraTorque, VectorX& tau);

  const OperationalPoints& points() const { return ops_; }
  /// The tasks as measured by the last computeTorque().
  const std::vector<TaskState>& taskStates() const { return states_; }

 private:
  const Model& model_;
  std::vector<PointTask> tasks_;
  VectorX qRest_;
  double Kw_, Kqd_;
  Data data_;
  OperationalPoints ops_;
  std::vector<TaskState> states_;
  StackedTaskVector xdd_, force_;
  TaskVector rows_;
  VectorX posture_, gamma0_, tauActuated_;
};

}  // namespace cosmos
