// Intermediate goals of a path and the GoalSequencer on synthetic trajectories: switching by
// tolerance (never by time), the final goal held for holdTime, stalls from a vanishing command and
// from lost progress, bounded replans, and no allocation per tick.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "allocation_counter.hpp"
#include "core/error.hpp"
#include "planner/goal_sequencer.hpp"

namespace cosmos {
namespace {

VectorX v2(double a, double b) { return (VectorX(2) << a, b).finished(); }

constexpr double kDt = 1e-3;  // [s] tick

std::vector<SequencerEventType> types(const GoalSequencer& s) {
  std::vector<SequencerEventType> t;
  for (const SequencerEvent& e : s.events()) t.push_back(e.type);
  return t;
}

TEST(IntermediateGoals, VerticesAfterTheStartWithLongSegmentsSplit) {
  const std::vector<VectorX> path = {v2(0, 0), v2(1, 0), v2(1, 0.2)};
  const std::vector<VectorX> plain = intermediateGoals(path);
  ASSERT_EQ(plain.size(), 2u);
  EXPECT_EQ(plain[0], path[1]);
  EXPECT_EQ(plain[1], path[2]);

  const std::vector<VectorX> split = intermediateGoals(path, 0.3);
  // ‖Δq‖∞ = 1 → 4 pieces of 0.25; 0.2 → 1 piece.
  ASSERT_EQ(split.size(), 5u);
  EXPECT_TRUE(split[0].isApprox(v2(0.25, 0)));
  EXPECT_TRUE(split[2].isApprox(v2(0.75, 0)));
  EXPECT_EQ(split[3], path[1]);
  EXPECT_EQ(split.back(), path.back());  // the user's goal, exactly
  for (std::size_t k = 1; k < split.size(); ++k)
    EXPECT_LE((split[k] - split[k - 1]).cwiseAbs().maxCoeff(), 0.3 + 1e-12);

  EXPECT_EQ(intermediateGoals({v2(3, 4)}), std::vector<VectorX>{v2(3, 4)});
  EXPECT_THROW(intermediateGoals({}), std::invalid_argument);
}

// A step far below the path's length is raised so that at most kMaxIntermediateGoals goals come
// out, evenly spaced as before; a negative or non-finite step is an error naming it.
TEST(IntermediateGoals, TinyStepsAreBoundedAndBadStepsAreErrors) {
  const std::vector<VectorX> path = {v2(0, 0), v2(1, 0), v2(1, 0.2)};
  const std::vector<VectorX> goals = intermediateGoals(path, 1e-9);
  EXPECT_LE(goals.size(), static_cast<std::size_t>(kMaxIntermediateGoals));
  EXPECT_GT(goals.size(), static_cast<std::size_t>(kMaxIntermediateGoals) - 3);
  EXPECT_EQ(goals.back(), path.back());
  // Raised step: 1.2 rad of ‖Δq‖∞ over kMax − 2 goals (1e-12: rounding of the interpolation).
  const double step = 1.2 / (kMaxIntermediateGoals - 2);
  for (std::size_t k = 1; k < goals.size(); ++k)
    EXPECT_LE((goals[k] - goals[k - 1]).cwiseAbs().maxCoeff(), step + 1e-12);

  for (double bad : {-0.1, std::nan(""), std::numeric_limits<double>::infinity()}) {
    try {
      intermediateGoals(path, bad);
      ADD_FAILURE() << bad << ": no error";
    } catch (const LoadError& e) {
      EXPECT_EQ(e.element(), "planner waypoint step");
    }
  }
  try {
    checkWaypointStep(-0.1);
    ADD_FAILURE() << "no error";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.reason(), "is -0.1 rad (must be 0 (no split) or positive and finite)");
  }
  EXPECT_NO_THROW(checkWaypointStep(0.0));
  EXPECT_NO_THROW(checkWaypointStep(1e-9));
}

/// Drives q at constant joint speed [rad/s] towards the sequencer's current goal and returns the
/// status once it is terminal or t reaches tEnd.
SequencerStatus drive(GoalSequencer& s, VectorX& q, double& t, double speed, double tEnd) {
  SequencerStatus status = s.status();
  while (t < tEnd) {
    status = s.update(t, q, speed);
    if (status != SequencerStatus::Tracking) return status;
    const VectorX e = s.currentGoal() - q;
    const double n = e.norm();
    if (n > 0.0) q += e * std::min(1.0, speed * kDt / n);
    t += kDt;
  }
  return status;
}

TEST(GoalSequencer, SwitchesByToleranceAndHoldsTheFinalGoal) {
  SequencerOptions options;  // waypoint 0.1 rad, goal 0.05 rad, hold 0.2 s
  GoalSequencer s(options);
  const std::vector<VectorX> goals = {v2(1, 0), v2(1, 1), v2(0, 1)};
  s.setGoals(goals, 0.0);
  VectorX q = v2(0, 0);
  double t = 0.0;
  EXPECT_EQ(drive(s, q, t, 0.5, 20.0), SequencerStatus::Reached);
  ASSERT_EQ(types(s), (std::vector<SequencerEventType>{
                          SequencerEventType::Started, SequencerEventType::Switched,
                          SequencerEventType::Switched, SequencerEventType::Reached}));
  const auto& e = s.events();
  // At 0.5 rad/s in straight lines: (1, 0) is within 0.1 rad (‖·‖∞) at (0.9, 0), t1 = 1.8 s.
  // Towards (1, 1) along (0.1, 1): within 0.1 once y = 0.9, at (0.99, 0.9), after 0.9·√1.01.
  // Towards (0, 1) along (−0.99, 0.1): within 0.05 once x = 0.05, after 0.94/0.99 of the
  // segment; then 0.2 s of hold.
  const double t1 = 1.8;
  const double t2 = t1 + 0.9 * std::sqrt(1.01) / 0.5;
  const double t3 = t2 + 0.94 / 0.99 * std::hypot(0.99, 0.1) / 0.5;
  EXPECT_NEAR(e[1].time, t1, 2 * kDt);
  EXPECT_EQ(e[1].goal, 1);
  EXPECT_NEAR(e[1].distance, 1.0, 1e-2);  // to the new goal (1, 1) from ≈ (0.9, 0)
  EXPECT_NEAR(e[2].time, t2, 2 * kDt);
  EXPECT_EQ(e[2].goal, 2);
  EXPECT_NEAR(e[3].time, t3 + 0.2, 3 * kDt);
  EXPECT_LE(e[3].distance, options.goalTolerance);
  EXPECT_EQ(s.replans(), 0);
  // Terminal: further ticks change nothing.
  EXPECT_EQ(s.update(t + 1.0, v2(5, 5), 1.0), SequencerStatus::Reached);
  EXPECT_EQ(s.events().size(), 4u);
}

TEST(GoalSequencer, NeverSwitchesByTime) {
  SequencerOptions options;
  options.stallTime = 1e9;  // no stall in this test
  GoalSequencer s(options);
  s.setGoals({v2(1, 0), v2(2, 0)}, 0.0);
  // Just outside the waypoint tolerance for a long time: the first goal stays current.
  for (double t = 0.0; t < 30.0; t += 0.01)
    EXPECT_EQ(s.update(t, v2(0.89, 0.0), 1.0), SequencerStatus::Tracking);
  EXPECT_EQ(s.currentIndex(), 0);
  EXPECT_EQ(s.update(30.0, v2(0.91, 0.0), 1.0), SequencerStatus::Tracking);
  EXPECT_EQ(s.currentIndex(), 1);
}

TEST(GoalSequencer, PassesSeveralCloseGoalsInOneTick) {
  GoalSequencer s;
  s.setGoals({v2(0.02, 0), v2(0.05, 0), v2(1, 0)}, 0.0);
  s.update(0.0, v2(0, 0), 1.0);
  EXPECT_EQ(s.currentIndex(), 2);
  EXPECT_EQ(types(s), (std::vector<SequencerEventType>{SequencerEventType::Started,
                                                       SequencerEventType::Switched,
                                                       SequencerEventType::Switched}));
}

TEST(GoalSequencer, HoldMustBeUninterrupted) {
  GoalSequencer s;
  s.setGoals({v2(0, 0)}, 0.0);
  double t = 0.0;
  for (; t < 0.15; t += kDt) EXPECT_EQ(s.update(t, v2(0.04, 0), 0.0), SequencerStatus::Tracking);
  s.update(t, v2(0.08, 0), 0.0);  // out of the 0.05 rad tolerance for one tick
  t += kDt;
  const double back = t;
  SequencerStatus status = SequencerStatus::Tracking;
  for (; status == SequencerStatus::Tracking && t < 1.0; t += kDt)
    status = s.update(t, v2(0.04, 0), 0.0);
  EXPECT_EQ(status, SequencerStatus::Reached);
  EXPECT_NEAR(s.events().back().time, back + 0.2, 1.5 * kDt);
}

TEST(GoalSequencer, ZeroCommandStallsAndReplansAreBounded) {
  SequencerOptions options;
  options.stallTime = 0.5;
  options.maxReplans = 2;
  GoalSequencer s(options);
  s.setGoals({v2(1, 0)}, 0.0);
  const VectorX stuck = v2(0.5, 0.0);
  double t = 0.0;
  auto waitForStall = [&] {
    const double since = t;
    SequencerStatus status = SequencerStatus::Tracking;
    for (; status == SequencerStatus::Tracking && t < since + 10.0; t += kDt)
      status = s.update(t, stuck, 0.0);
    return std::pair(status, t - kDt - since);
  };
  auto [status, after] = waitForStall();
  EXPECT_EQ(status, SequencerStatus::ReplanNeeded);
  EXPECT_NEAR(after, 0.5, 1.5 * kDt);
  EXPECT_EQ(s.update(t, stuck, 0.0), SequencerStatus::ReplanNeeded);  // until the caller answers
  s.setGoals({v2(0.5, 0.5), v2(1, 0)}, t);
  EXPECT_EQ(s.replans(), 1);
  EXPECT_EQ(s.status(), SequencerStatus::Tracking);
  std::tie(status, after) = waitForStall();
  EXPECT_EQ(status, SequencerStatus::ReplanNeeded);
  s.reportReplanFailure(t);
  EXPECT_EQ(s.replans(), 2);
  std::tie(status, after) = waitForStall();
  EXPECT_EQ(status, SequencerStatus::Failed);  // the third stall: no replan left
  EXPECT_EQ(s.update(t + 5.0, v2(1, 0), 0.0), SequencerStatus::Failed);
  EXPECT_EQ(types(s), (std::vector<SequencerEventType>{
                          SequencerEventType::Started, SequencerEventType::Stalled,
                          SequencerEventType::Replanned, SequencerEventType::Stalled,
                          SequencerEventType::ReplanFailed, SequencerEventType::GaveUp}));
  EXPECT_EQ(s.events().back().replans, 2);
  EXPECT_STREQ(sequencerEventName(s.events()[4].type), "replan_failed");
}

TEST(GoalSequencer, NoProgressStallsDespiteACommand) {
  SequencerOptions options;  // stall after 1 s without 0.01 rad of progress
  GoalSequencer s(options);
  s.setGoals({v2(1, 0)}, 0.0);
  // The arm is driven (command 1) but circles the point (0.5, 0) at radius 0.1: a local minimum.
  SequencerStatus status = SequencerStatus::Tracking;
  double t = 0.0;
  for (; status == SequencerStatus::Tracking && t < 10.0; t += kDt)
    status = s.update(t, v2(0.5 + 0.1 * std::cos(5 * t), 0.1 * std::sin(5 * t)), 1.0);
  EXPECT_EQ(status, SequencerStatus::ReplanNeeded);
  // The best distance, 0.4 rad, is the first one (the circle's point nearest the goal); the circle
  // comes back to it every 2π/5 s but never closer by 0.01 rad: a stall 1 s after the start.
  EXPECT_NEAR(s.events().back().time, 1.0, 1.5 * kDt);
  EXPECT_NEAR(s.events().back().distance, 0.4, 0.1);
}

TEST(GoalSequencer, SlowSteadyProgressIsNotAStall) {
  GoalSequencer s;  // 0.01 rad per 1 s counts as progress
  s.setGoals({v2(0.5, 0)}, 0.0);
  VectorX q = v2(0, 0);
  double t = 0.0;
  // 0.02 rad/s with a small command: 25 s to the goal, never a stall.
  EXPECT_EQ(drive(s, q, t, 0.02, 60.0), SequencerStatus::Reached);
  EXPECT_EQ(s.events().size(), 2u);
}

TEST(GoalSequencer, UpdateAllocatesNothing) {
  SequencerOptions options;
  options.stallTime = 0.3;
  GoalSequencer s(options);
  s.setGoals({v2(0.5, 0), v2(0.5, 0.5), v2(0, 0.5)}, 0.0);
  // The trajectory through the goals, made before counting: (0,0) → (0.5,0) → (0.5,0.5) →
  // (0,0.5) at 1 mm per tick, then resting on the last goal.
  std::vector<VectorX> trajectory;
  for (int k = 0; k <= 500; ++k) trajectory.push_back(v2(0.001 * k, 0));
  for (int k = 0; k <= 500; ++k) trajectory.push_back(v2(0.5, 0.001 * k));
  for (int k = 0; k <= 500; ++k) trajectory.push_back(v2(0.5 - 0.001 * k, 0.5));
  for (int k = 0; k < 300; ++k) trajectory.push_back(v2(0, 0.5));
  SequencerStatus status = SequencerStatus::Tracking;
  const long allocations = test::allocationsDuring([&] {
    for (std::size_t k = 0; k < trajectory.size(); ++k)
      status = s.update(static_cast<double>(k) * kDt, trajectory[k], 1.0);
  });
  EXPECT_EQ(status, SequencerStatus::Reached);
  EXPECT_EQ(s.events().size(), 4u);  // started, two switches, reached: recorded without allocating
  EXPECT_EQ(allocations, 0);

  GoalSequencer stall(options);
  stall.setGoals({v2(1, 0)}, 0.0);
  const VectorX stuck = v2(0.2, 0);
  const long stallAllocations = test::allocationsDuring([&] {
    for (int k = 0; k < 1000; ++k) stall.update(k * kDt, stuck, 0.0);
  });
  EXPECT_EQ(stall.status(), SequencerStatus::ReplanNeeded);
  EXPECT_EQ(stallAllocations, 0);
}

// The carrot: from where the arm is, along the goals at carrotSpeed while the arm follows it
// exactly, each goal passed as the carrot reaches it, braking at carrotDeceleration a into the
// last one (speed √(2 a ℓ) with ℓ the route left); with the arm held still it slows down and waits
// at waypointTolerance, then the stall watch asks for a replan.
TEST(GoalSequencer, CarrotSlidesAtItsSpeedAndWaitsForTheArm) {
  SequencerOptions options;
  options.carrotSpeed = 1.0;
  options.waypointTolerance = 0.1;
  GoalSequencer s(options);
  s.setGoals({v2(0.5, 0), v2(0.5, 0.5)}, 0.0);
  VectorX q = v2(0, 0);
  SequencerStatus status = SequencerStatus::Tracking;
  double t = 0.0;
  const long allocations = test::allocationsDuring([&] {
    for (int k = 0; status == SequencerStatus::Tracking && k < 2000; ++k) {
      t = k * kDt;
      status = s.update(t, q, 1.0);
      q = s.target();  // the arm is where the carrot is
    }
  });
  EXPECT_EQ(allocations, 0);
  ASSERT_EQ(status, SequencerStatus::Reached);
  // 1 rad/s, a = 2 rad/s² over 0.5 + 0.5 rad: full speed until ℓ = 0.25 rad (0.75 s), then
  // ℓ(τ) = (0.5 − τ)², within goalTolerance 0.05 at τ = 0.5 − √0.05, held for 0.2 s.
  EXPECT_NEAR(t, 0.75 + 0.5 - std::sqrt(0.05) + 0.2, 2 * kDt);
  ASSERT_EQ(s.events().size(), 3u);  // started, switched at 0.5 s, reached
  EXPECT_EQ(s.events()[1].type, SequencerEventType::Switched);
  EXPECT_NEAR(s.events()[1].time, 0.5, 2 * kDt);

  GoalSequencer held(options);
  held.setGoals({v2(1, 0)}, 0.0);
  const VectorX still = v2(0, 0);
  for (int k = 0; k < 500; ++k) held.update(k * kDt, still, 1.0);
  EXPECT_LT(held.target()[0], options.waypointTolerance);
  EXPECT_GT(held.target()[0], 0.9 * options.waypointTolerance);
  EXPECT_EQ(held.status(), SequencerStatus::Tracking);
  for (int k = 500; k < 1200; ++k) held.update(k * kDt, still, 1.0);
  EXPECT_EQ(held.status(), SequencerStatus::ReplanNeeded);
}

// The carrot of a lagging arm (q̇ = (c − q)/τ), pushed back 0.3 rad at 1 s, with the joint speed
// bound of carrotSpeedWithin every tick (joint 2 slower): it never moves a joint faster than its
// bound, never advances while the arm is waypointTolerance or more behind, only moves forward
// along the route (the ‖·‖∞ length it travels is the route's), and the goal is reached.
TEST(GoalSequencer, CarrotStaysWithinTheBoundOfALaggingPushedArm) {
  SequencerOptions options;
  options.carrotSpeed = 2.0;
  options.waypointTolerance = 0.2;
  GoalSequencer s(options);
  const std::vector<VectorX> route = {v2(0.4, 0.1), v2(0.4, 0.6), v2(-0.2, 0.8)};
  s.setGoals(route, 0.0);
  const VectorX jointSpeed = v2(1.0, 0.25);  // [rad/s]
  // From q = 0: 0.4 s + 2 s + 0.8 s at the bounds (0.4, 0.5 and 0.6 rad at ‖·‖∞ speeds 1, 0.25
  // and 0.75 rad/s).
  VectorX q = v2(0, 0);
  VectorX before = q;
  double travelled = 0.0, t = 0.0;
  bool pushed = false;
  SequencerStatus status = SequencerStatus::Tracking;
  for (int k = 0; status == SequencerStatus::Tracking && k < 20000; ++k) {
    t = k * kDt;
    const double lag = (q - s.target()).cwiseAbs().maxCoeff();
    const int index = s.currentIndex();
    status = s.update(t, q, 1.0);
    const VectorX step = s.target() - before;
    // A tick that passes a goal moves the rest of its step at the last segment's bound.
    if (k > 0 && s.currentIndex() == index) {
      // 1e-12: rounding of the steps.
      EXPECT_LE(std::abs(step[0]), jointSpeed[0] * kDt + 1e-12) << t;
      EXPECT_LE(std::abs(step[1]), jointSpeed[1] * kDt + 1e-12) << t;
    }
    if (lag >= options.waypointTolerance) {
      EXPECT_EQ(step.cwiseAbs().maxCoeff(), 0.0) << t;
    }
    travelled += step.cwiseAbs().maxCoeff();
    before = s.target();
    s.limitCarrotSpeed(s.carrotSpeedWithin(jointSpeed));
    q += (s.target() - q) * (kDt / 0.1);  // τ = 0.1 s
    if (!pushed && t >= 1.0) {
      q -= v2(0.0, 0.3);
      pushed = true;
    }
  }
  ASSERT_EQ(status, SequencerStatus::Reached);
  double length = route.front().cwiseAbs().maxCoeff();
  for (std::size_t k = 1; k < route.size(); ++k)
    length += (route[k] - route[k - 1]).cwiseAbs().maxCoeff();
  // A tick that passes a goal counts its step's ‖·‖∞, not the sum of its two pieces: 3 ticks.
  EXPECT_NEAR(travelled, length, 3 * kDt);
  // At least the time at the bounds, 3.2 s; the braking (0.19 s from 0.75 rad/s), the 0.2 s
  // hold, the arm's lag and the push's wait add less than 0.6 s (3.57 s).
  EXPECT_GT(t, 3.2);
  EXPECT_LT(t, 3.8);
}

}  // namespace
}  // namespace cosmos
