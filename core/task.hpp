// Task-space references and errors of an operational point (nakanishi §4): position, and
// orientation as a unit quaternion with the error of nakanishi (72).
#pragma once

#include "core/data.hpp"
#include "core/operational_space.hpp"

namespace cosmos {

/// The desired motion of an operational point at one instant, world frame.
struct TaskReference {
  Vector3 p = Vector3::Zero();                                      ///< position p_d [m]
  Vector3 pd = Vector3::Zero();                                     ///< velocity ṗ_d [m/s]
  Vector3 pdd = Vector3::Zero();                                    ///< acceleration p̈_d [m/s²]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< α_d
  Vector3 w = Vector3::Zero();   ///< angular velocity ω_d [rad/s]
  Vector3 wd = Vector3::Zero();  ///< angular acceleration ω̇_d [rad/s²]
};

/// Task-space feedback gains (nakanishi (74-78)), diagonal.
struct TaskGains {
  Vector3 Kp = Vector3::Constant(100.0);  ///< position stiffness [1/s²] (velocity laws: [1/s])
  Vector3 Kd = Vector3::Constant(20.0);   ///< position damping [1/s]
  Vector3 Ko = Vector3::Constant(100.0);  ///< orientation stiffness
  Vector3 Ka = Vector3::Constant(20.0);   ///< angular damping [1/s]
};

/// The measured state of an operational point: position, orientation, velocity, and J̇ q̇.
struct TaskState {
  Vector3 p = Vector3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Vector3 pd = Vector3::Zero();
  Vector3 w = Vector3::Zero();
};

/// e_o = η_d ε − η ε_d + [ε_d ×] ε (nakanishi (72)): zero when the orientations agree, ≈ −½ of
/// the rotation vector taking the current orientation to the desired one (world frame) when small.
Vector3 quaternionError(const Eigen::Quaterniond& desired, const Eigen::Quaterniond& current);

/// The operational point's state from data after forwardKinematics(q, v).
TaskState measureTask(const Model& model, const Data& data, int frame);

/// Reference acceleration ẍ_r (nakanishi (77-79)): p̈_d + K_d (ṗ_d − ṗ) + K_p (p_d − p), and
/// ω̇_d + K_a (ω_d − ω) − K_o e_o. Writes the rows of `type` (3 or 6) into xdd.
void referenceAcceleration(const TaskReference& ref, const TaskState& x, const TaskGains& gains,
                           TaskType type, TaskVector& xdd);

/// Reference velocity ẋ_r (nakanishi (74-76)): ṗ_d + K_p (p_d − p), and ω_d − K_o e_o.
void referenceVelocity(const TaskReference& ref, const TaskState& x, const TaskGains& gains,
                       TaskType type, TaskVector& xd);

}  // namespace cosmos
