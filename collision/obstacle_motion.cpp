#include "collision/obstacle_motion.hpp"

#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace cosmos {

namespace {

bool finite(const Vector3& v) { return v.allFinite(); }

/// Index k of the waypoint segment [t_k, t_k+1] containing t, for t_0 ≤ t < t_last.
std::size_t segmentOf(const std::vector<Waypoint>& w, double t) {
  std::size_t k = 0;
  while (k + 2 < w.size() && t >= w[k + 1].time) ++k;
  return k;
}

}  // namespace

void checkMotion(const ObstacleMotion& motion, const std::string& element) {
  if (!finite(motion.velocity) || !finite(motion.angularVelocity) || !finite(motion.amplitude) ||
      !std::isfinite(motion.frequency) || !std::isfinite(motion.phase))
    throw LoadError({}, 0, element, "motion has a non-finite value");
  if (motion.frequency < 0.0) throw LoadError({}, 0, element, "sinusoid frequency is negative");
  if (motion.type == MotionType::Waypoints) {
    if (motion.waypoints.empty())
      throw LoadError({}, 0, element, "waypoint motion without waypoints");
    for (std::size_t k = 0; k < motion.waypoints.size(); ++k) {
      const Waypoint& w = motion.waypoints[k];
      if (!std::isfinite(w.time) || !finite(w.position))
        throw LoadError({}, 0, element, "waypoint " + std::to_string(k) + " is not finite");
      if (k > 0 && w.time <= motion.waypoints[k - 1].time)
        throw LoadError(
            {}, 0, element,
            "waypoint times must increase strictly (waypoint " + std::to_string(k) + ")");
    }
  }
}

SE3 obstaclePoseAt(const SE3& X0, const ObstacleMotion& motion, double t) {
  SE3 X = X0;
  switch (motion.type) {
    case MotionType::Fixed:
      break;
    case MotionType::ConstantVelocity:
      X.p += motion.velocity * t;
      if (!motion.angularVelocity.isZero()) {
        const double angle = motion.angularVelocity.norm() * t;
        X.R =
            Eigen::AngleAxisd(angle, motion.angularVelocity.normalized()).toRotationMatrix() * X.R;
      }
      break;
    case MotionType::Waypoints: {
      const std::vector<Waypoint>& w = motion.waypoints;
      if (t < w.front().time) break;
      if (t >= w.back().time) {
        X.p = w.back().position;
        break;
      }
      const std::size_t k = segmentOf(w, t);
      const double s = (t - w[k].time) / (w[k + 1].time - w[k].time);
      X.p = (1.0 - s) * w[k].position + s * w[k + 1].position;
      break;
    }
    case MotionType::Sinusoid:
      X.p +=
          motion.amplitude * std::sin(2.0 * std::numbers::pi * motion.frequency * t + motion.phase);
      break;
  }
  return X;
}

Vector3 obstacleVelocityAt(const ObstacleMotion& motion, double t) {
  switch (motion.type) {
    case MotionType::Fixed:
      return Vector3::Zero();
    case MotionType::ConstantVelocity:
      return motion.velocity;
    case MotionType::Waypoints: {
      const std::vector<Waypoint>& w = motion.waypoints;
      if (t < w.front().time || t >= w.back().time || w.size() < 2) return Vector3::Zero();
      const std::size_t k = segmentOf(w, t);
      return (w[k + 1].position - w[k].position) / (w[k + 1].time - w[k].time);
    }
    case MotionType::Sinusoid: {
      const double omega = 2.0 * std::numbers::pi * motion.frequency;
      return motion.amplitude * omega * std::cos(omega * t + motion.phase);
    }
  }
  return Vector3::Zero();
}

Vector3 obstacleAngularVelocityAt(const ObstacleMotion& motion, double /*t*/) {
  return motion.type == MotionType::ConstantVelocity ? motion.angularVelocity : Vector3::Zero();
}

}  // namespace cosmos
