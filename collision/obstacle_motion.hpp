// How an obstacle moves: its pose and velocity as functions of time, so that the proximity set and
// the fields built on it are time-varying (khatib §6, moving obstacles).
//
// Motions translate the obstacle; its orientation stays that of the initial pose, except that a
// constant velocity may also turn it at a constant angular velocity ω (world frame, about its
// origin: a slow tumble).
//   fixed:              p(t) = p0
//   constant velocity:  p(t) = p0 + v t,  R(t) = exp([ω] t) R0
//   waypoints:          p(t) piecewise linear through (t_k, p_k), p0 before t_0, p_last after
//   sinusoid:           p(t) = p0 + a sin(2π f t + φ)
#pragma once

#include <vector>

#include "core/spatial.hpp"

namespace cosmos {

enum class MotionType { Fixed, ConstantVelocity, Waypoints, Sinusoid };

struct Waypoint {
  double time = 0.0;                   ///< [s]
  Vector3 position = Vector3::Zero();  ///< world [m]
};

struct ObstacleMotion {
  MotionType type = MotionType::Fixed;
  Vector3 velocity = Vector3::Zero();         ///< constant velocity [m/s]
  Vector3 angularVelocity = Vector3::Zero();  ///< constant velocity: world ω [rad/s]
  std::vector<Waypoint> waypoints;            ///< strictly increasing times
  Vector3 amplitude = Vector3::Zero();        ///< sinusoid amplitude [m]
  double frequency = 0.0;                     ///< sinusoid frequency [Hz]
  double phase = 0.0;                         ///< sinusoid phase [rad]

  bool moving() const { return type != MotionType::Fixed; }
};

/// Throws LoadError naming `element` for non-finite values, waypoint times not strictly
/// increasing, or a negative frequency.
void checkMotion(const ObstacleMotion& motion, const std::string& element);

/// X_world,shape at time t [s] of an obstacle whose pose at t = 0 is X0.
SE3 obstaclePoseAt(const SE3& X0, const ObstacleMotion& motion, double t);

/// Linear velocity [m/s] of the obstacle's origin at time t.
Vector3 obstacleVelocityAt(const ObstacleMotion& motion, double t);

/// Angular velocity ω [rad/s] (world frame) of the obstacle at time t: a point r from its origin
/// moves at obstacleVelocityAt + ω × r.
Vector3 obstacleAngularVelocityAt(const ObstacleMotion& motion, double t);

}  // namespace cosmos
