// Intermediate goals of a path and the tolerance-switched goal sequence with stall detection.
#include "planner/goal_sequencer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"
#include "core/kinematics.hpp"

namespace cosmos {

void checkWaypointStep(double maxJointStep) {
  if (maxJointStep == 0.0 || (maxJointStep > 0.0 && std::isfinite(maxJointStep))) return;
  std::ostringstream reason;
  reason << "is " << maxJointStep << " rad (must be 0 (no split) or positive and finite)";
  throw LoadError("", 0, "planner waypoint step", reason.str());
}

std::vector<VectorX> intermediateGoals(const std::vector<VectorX>& path, double maxJointStep) {
  if (path.empty()) throw std::invalid_argument("intermediateGoals: empty path");
  checkWaypointStep(maxJointStep);
  // With d_k = ‖Δq_k‖∞ over the K segments, Σ ceil(d_k / s) ≤ Σ d_k / s + K ≤ kMax when
  // s ≥ Σ d_k / (kMax − K).
  const auto segments = static_cast<double>(path.size() - 1);
  double step = 0.0;
  if (maxJointStep > 0.0 && segments < kMaxIntermediateGoals) {
    double length = 0.0;
    for (std::size_t k = 1; k < path.size(); ++k)
      length += (path[k] - path[k - 1]).cwiseAbs().maxCoeff();
    step = std::max(maxJointStep, length / (kMaxIntermediateGoals - segments));
  }
  std::vector<VectorX> goals;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const VectorX delta = path[k] - path[k - 1];
    const int pieces =
        step > 0.0 ? std::max(1, static_cast<int>(std::ceil(delta.cwiseAbs().maxCoeff() / step)))
                   : 1;
    for (int j = 1; j < pieces; ++j) goals.push_back(path[k - 1] + delta * (double(j) / pieces));
    goals.push_back(path[k]);
  }
  if (goals.empty()) goals.push_back(path.front());  // a one-state path: its state is the goal
  return goals;
}

std::vector<SE3> goalPoses(const Model& model, int frame, const std::vector<VectorX>& goals) {
  Data data(model);
  std::vector<SE3> poses;
  for (const VectorX& q : goals) {
    forwardKinematics(model, data, q);
    poses.push_back(framePlacement(model, data, frame));
  }
  return poses;
}

const char* sequencerEventName(SequencerEventType type) {
  switch (type) {
    case SequencerEventType::Started:
      return "started";
    case SequencerEventType::Switched:
      return "switched";
    case SequencerEventType::Stalled:
      return "stalled";
    case SequencerEventType::Replanned:
      return "replanned";
    case SequencerEventType::ReplanFailed:
      return "replan_failed";
    case SequencerEventType::Reached:
      return "reached";
    case SequencerEventType::GaveUp:
      return "gave_up";
  }
  return "unknown";
}

void StallWatch::restart(double t) {
  lastProgress_ = t;
  quietSince_ = -1.0;
  fresh_ = true;
}

bool StallWatch::update(double t, double distance, double activity, const StallOptions& options) {
  if (fresh_ || distance < best_ - options.minProgress) {
    best_ = distance;
    lastProgress_ = t;
    fresh_ = false;
  }
  if (activity < options.quiet) {
    if (quietSince_ < 0.0) quietSince_ = t;
  } else {
    quietSince_ = -1.0;
  }
  const bool noProgress = t - lastProgress_ >= options.time;
  const bool quiet = quietSince_ >= 0.0 && t - quietSince_ >= options.time;
  return noProgress || quiet;
}

GoalSequencer::GoalSequencer(SequencerOptions options) : options_(options) {}

void GoalSequencer::record(SequencerEventType type, double t, double distance) {
  events_.push_back({type, t, current_, goalCount(), distance, replans_});
}

void GoalSequencer::restartStallWatch(double t) {
  stall_.restart(t);
  holdSince_ = -1.0;
}

void GoalSequencer::setGoals(std::vector<VectorX> goals, double t) {
  if (goals.empty()) throw std::invalid_argument("GoalSequencer::setGoals: empty goal list");
  goals_ = std::move(goals);
  current_ = 0;
  carrot_ = goals_.front();
  carrotTime_ = -1.0;
  carrotLimit_ = options_.carrotSpeed;
  routeLeft_.assign(goals_.size(), 0.0);
  for (std::size_t k = goals_.size() - 1; k-- > 0;)
    routeLeft_[k] = routeLeft_[k + 1] + (goals_[k + 1] - goals_[k]).cwiseAbs().maxCoeff();
  status_ = SequencerStatus::Tracking;
  restartStallWatch(t);
  // Room for every event update() can record before the next setGoals: one switch per goal and
  // one stall, gave-up or reached event.
  events_.reserve(events_.size() + goals_.size() + 3);
  if (started_) ++replans_;
  record(started_ ? SequencerEventType::Replanned : SequencerEventType::Started, t, 0.0);
  started_ = true;
}

void GoalSequencer::reportReplanFailure(double t) {
  ++replans_;
  status_ = SequencerStatus::Tracking;
  restartStallWatch(t);
  events_.reserve(events_.size() + goals_.size() + 3);
  record(SequencerEventType::ReplanFailed, t, 0.0);
}

void GoalSequencer::advanceCarrot(double t, const VectorX& q) {
  if (carrotTime_ < 0.0) carrot_ = q;  // a new goal list: the route starts where the arm is
  // Full speed while the arm is within half the tolerance of the carrot, slower beyond, waiting
  // at the tolerance: a smooth governor (a carrot that runs and stops would make its pose, with
  // the velocity feed-forward, jump back and forth). Half: the arm's self-motion may trail the
  // carrot's configuration by a steady offset with the hand on track.
  const double lag = (q - carrot_).cwiseAbs().maxCoeff() / options_.waypointTolerance;
  const double left = (goals_[current_] - carrot_).cwiseAbs().maxCoeff() +
                      routeLeft_[static_cast<std::size_t>(current_)];
  const double speed = std::min(
      {options_.carrotSpeed, carrotLimit_, std::sqrt(2.0 * options_.carrotDeceleration * left)});
  double step =
      carrotTime_ < 0.0 ? 0.0 : speed * std::clamp(2.0 * (1.0 - lag), 0.0, 1.0) * (t - carrotTime_);
  carrotTime_ = t;
  if (step <= 0.0) return;
  for (;;) {
    const double remaining = (goals_[current_] - carrot_).cwiseAbs().maxCoeff();
    if (step < remaining) {
      carrot_ += (goals_[current_] - carrot_) * (step / remaining);
      return;
    }
    carrot_ = goals_[current_];
    if (finalGoalActive()) return;
    step -= remaining;
    ++current_;
    restartStallWatch(t);
    record(SequencerEventType::Switched, t, (q - goals_[current_]).cwiseAbs().maxCoeff());
  }
}

double GoalSequencer::carrotSpeedWithin(const VectorX& jointSpeed) const {
  double speed = std::numeric_limits<double>::infinity();
  if (goals_.empty()) return speed;
  const double span = (goals_[current_] - carrot_).cwiseAbs().maxCoeff();
  for (Eigen::Index k = 0; k < jointSpeed.size(); ++k) {
    const double d = std::abs(goals_[current_][k] - carrot_[k]);
    if (d > 0.0) speed = std::min(speed, jointSpeed[k] * span / d);
  }
  return speed;
}

SequencerStatus GoalSequencer::update(double t, const VectorX& q, double commandNorm) {
  if (status_ != SequencerStatus::Tracking || goals_.empty()) return status_;
  if (carrotOn()) advanceCarrot(t, q);
  double distance = (q - goals_[current_]).cwiseAbs().maxCoeff();
  // Pass every intermediate goal already within tolerance (several at once when they are close).
  while (!carrotOn() && !finalGoalActive() && distance <= options_.waypointTolerance) {
    ++current_;
    restartStallWatch(t);
    distance = (q - goals_[current_]).cwiseAbs().maxCoeff();
    record(SequencerEventType::Switched, t, distance);
  }
  if (finalGoalActive() && distance <= options_.goalTolerance) {
    if (holdSince_ < 0.0) holdSince_ = t;
    // 1e-9 s: ticks accumulate rounding in t.
    if (t - holdSince_ >= options_.holdTime - 1e-9) {
      status_ = SequencerStatus::Reached;
      record(SequencerEventType::Reached, t, distance);
    }
    return status_;
  }
  holdSince_ = -1.0;

  const StallOptions stall{options_.stallTime, options_.stallCommand, options_.minProgress};
  if (stall_.update(t, (q - goals_[current_]).norm(), commandNorm, stall)) {
    if (replans_ < options_.maxReplans) {
      status_ = SequencerStatus::ReplanNeeded;
      record(SequencerEventType::Stalled, t, distance);
    } else {
      status_ = SequencerStatus::Failed;
      record(SequencerEventType::GaveUp, t, distance);
    }
  }
  return status_;
}

}  // namespace cosmos
