// The servo step (DESIGN.md "One control step", khatib §3, §7) as a stage of its own: one function
// over a Model/Data pair that, for the measured state (q, q̇) at time t, runs
//
//   constraints active at t → coefficients (when due, or when that set changed) → proximity
//   within ρ0 → fields → torque, yielding to the barriers
//   (fields/barrier_yield.hpp) → saturation
//
// and returns one status. Each quantity of a tick is computed once. The controller's workspace is
// the step's one robot Data: the coefficient pass (Controller::updateCoefficients, at the
// coefficient rate) or else Controller::computeKinematics leaves the placements, body velocities
// and joint Jacobians at (q, q̇) there, and computeProximity, computeFields and computeTorque all
// read them (before, the episode ran computeJointJacobians on a Data of its own and the
// controller forward kinematics again on its private one). M⁻¹ at q: the coefficient pass's on a
// coefficient tick; between coefficient ticks computeFields computes it once when a pair or a
// joint limit needs it (the coefficient pass's is then up to a coefficient period old, and handing
// that to the fields let a replanning PUMA at 225 Hz touch an obstacle, tests/app/
// planner_episode_test). The torques of the fields are held between proximity ticks when the
// proximity set runs with the coefficients (khatib §7).
//
// Where: in fields/, because the step uses the fields and fields/ already sits above core and
// collision (DESIGN.md layout, core ← collision ← fields); a library of its own would add a folder
// to the fixed top level for two files. The goals, planner calls, evaluation and recording around
// it are the application's (app/run/episode.cpp).
#pragma once

#include "collision/collision_model.hpp"
#include "core/controller.hpp"
#include "core/simulator.hpp"
#include "fields/fields.hpp"

namespace cosmos {

/// What one servo step reports, the most severe first: NonFinite > Penetration > Saturated >
/// Singular > Ok.
enum class ServoStatus {
  Ok,
  Singular,     ///< the law treated some task direction as singular (torques finite all the same)
  Saturated,    ///< some joint torque was beyond its effort limit and was saturated
  Penetration,  ///< some field pair at ρ ≤ 0 (FieldResult::Penetration)
  /// The fields or the law produced a non-finite value: the offending term was replaced (fields:
  /// zero torque or the pair skipped; law: joint damping, ControlStatus::NonFinite).
  NonFinite,
};
inline constexpr int kServoStatusCount = 5;

/// Short name of a status, e.g. "non_finite".
const char* servoStatusName(ServoStatus status);

/// Everything the step is built from, const afterwards. Holds references: the models and the field
/// options must outlive it.
struct ServoModel {
  /// `model`: the controller's model; `collision`: the robot's geometry and the obstacles, on
  /// `model`'s bodies; `fields`: checked by checkFieldOptions; `dt`: the plant's step [s].
  ServoModel(const Model& model, const CollisionModel& collision, const FieldOptions& fields,
             double dt, const RateOptions& rates = {});

  const Model& model;
  const CollisionModel& collision;
  const FieldOptions& fields;
  double dt;          ///< [s]
  RateOptions rates;  ///< servo and coefficient rates (0: every plant step)
  /// Range of the proximity query [m], at least proximityRange(fields) (the default).
  double range;
  /// The proximity set and the fields run with the coefficients and are held in between (khatib
  /// §7, DESIGN.md "optionally the proximity set"); false: every servo tick.
  bool proximityWithCoefficients = false;
  bool limitEffort = true;  ///< saturate Γ to ±model.effortLimit
};

/// The step's workspace, sized once from a ServoModel; servoStep allocates nothing.
struct ServoData {
  /// `controller`: the law, built on servoModel.model and reset at the initial state; it must
  /// outlive the data. Its workspace (Controller::data) is the step's robot Data.
  ServoData(const ServoModel& model, Controller& controller);

  Controller& controller;
  CollisionData collision;  ///< the proximities at the last proximity tick
  FieldData fields;         ///< the fields at the last proximity tick (torques held in between)
  RateSchedule schedule;    ///< when the servo (for the caller) and the coefficients are due
  VectorX tau;              ///< Γ commanded: the law's plus the fields' [N·m], [N], size nv
  VectorX applied;          ///< Γ saturated to ±effortLimit (limitEffort), size nv
  int saturatedJoints = 0;  ///< joints beyond their limit at the last step
  /// Active pairs whose push by the law was limited at the last step (fields/barrier_yield.hpp).
  int yieldedPairs = 0;
  VectorX noTorque;              ///< empty: the law's torque without the fields' (computeTorque)
  bool coefficientTick = false;  ///< the last step updated the coefficients
  bool proximityTick = false;    ///< the last step computed proximities and fields
  FieldResult fieldResult = FieldResult::Ok;
  ControlStatus controlStatus = ControlStatus::Ok;

  /// The robot Data at the measured state of the last step (the controller's workspace).
  const Data& robot() const { return controller.data(); }
};

/// One servo tick at the measured state (q, q̇) (sizes nq, nv) and time t [s] toward `reference`:
/// writes data.tau, data.applied and the stage results in data, returns the tick's status. Call it
/// when data.schedule.servoDue(t). Allocates nothing; the torque is finite whatever the state.
ServoStatus servoStep(const ServoModel& model, ServoData& data, const VectorX& q, const VectorX& v,
                      const TaskReference& reference, double t);

}  // namespace cosmos
