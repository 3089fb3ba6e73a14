// Planning a MotionBenchMaker problem and the benchmark statistics.
#include "planner/mbm.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

namespace cosmos {

CollisionModel mbmWorld(const CollisionModel& robot, const MbmProblem& problem) {
  CollisionModel world = robot;
  for (const MbmObstacle& o : problem.obstacles) world.addObstacle(o.name, o.shape, o.pose);
  return world;
}

MbmOutcome planMbmProblem(const Model& model, const CollisionModel& robot,
                          const MbmProblem& problem, const PlannerOptions& options,
                          double recheckResolution) {
  MbmOutcome out;
  out.id = problem.id;
  out.family = problem.family;
  const CollisionModel world = mbmWorld(robot, problem);
  JointSpacePlanner planner(model, world, options);
  PlannerOptions judgeOptions = options;
  judgeOptions.clearance = 0.0;
  std::unique_ptr<JointSpacePlanner> judge;
  if (options.clearance != 0.0)
    judge = std::make_unique<JointSpacePlanner>(model, world, judgeOptions);
  JointSpacePlanner& checker = judge ? *judge : planner;
  const StateCheck start = checker.checkState(problem.start);
  const StateCheck goal = checker.checkState(problem.goal);
  out.startValid = start.valid;
  out.goalValid = goal.valid;
  if (!start.valid || !goal.valid) {
    out.skipped = true;
    out.skipReason = !start.valid ? "start: " + start.reason : "goal: " + goal.reason;
    return out;
  }
  PlanResult plan = planner.plan(problem.start, problem.goal);
  out.planSuccess = plan.success;
  out.planTime = plan.totalTime;
  out.planCpuTime = plan.cpuTime;
  out.statesChecked = plan.statesChecked;
  out.exactChecks = plan.exactChecks;
  out.exactRejections = plan.exactRejections;
  out.attempts = plan.attempts;
  out.status = plan.status;
  out.path = std::move(plan.path);
  if (out.planSuccess && recheckResolution > 0.0)
    for (std::size_t k = 1; k < out.path.size() && out.recheckValid; ++k)
      out.recheckValid = planner.checkMotion(out.path[k - 1], out.path[k], 0.0, recheckResolution);
  return out;
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * values.size()));
  return values[std::clamp<std::size_t>(rank, 1, values.size()) - 1];
}

namespace {

MbmFamilySummary summarize(const std::string& family, const std::vector<const MbmOutcome*>& rows) {
  MbmFamilySummary s;
  s.family = family;
  std::vector<double> times, cpuTimes, states;
  long checked = 0, exact = 0;
  for (const MbmOutcome* o : rows) {
    ++s.problems;
    if (o->skipped) {
      ++s.skipped;
      continue;
    }
    times.push_back(o->planTime);
    cpuTimes.push_back(o->planCpuTime);
    states.push_back(static_cast<double>(o->statesChecked));
    if (o->planSuccess) ++s.planSuccesses;
    if (o->planSuccess && !o->recheckValid) ++s.recheckFailures;
    checked += o->statesChecked;
    exact += o->exactChecks;
    s.exactRejections += o->exactRejections;
  }
  s.exactCheckShare = checked > 0 ? static_cast<double>(exact) / static_cast<double>(checked) : 0.0;
  const int planned = s.problems - s.skipped;
  s.planSuccessRate = planned > 0 ? static_cast<double>(s.planSuccesses) / planned : 0.0;
  s.planTimeMedian = percentile(times, 50.0);
  s.planTimeP95 = percentile(times, 95.0);
  s.planCpuTimeMedian = percentile(cpuTimes, 50.0);
  s.statesCheckedMedian = percentile(states, 50.0);
  return s;
}

}  // namespace

std::vector<MbmFamilySummary> summarizeMbm(const std::vector<MbmOutcome>& outcomes) {
  std::vector<std::string> families;
  for (const MbmOutcome& o : outcomes)
    if (std::find(families.begin(), families.end(), o.family) == families.end())
      families.push_back(o.family);
  std::vector<MbmFamilySummary> rows;
  std::vector<const MbmOutcome*> all;
  for (const std::string& f : families) {
    std::vector<const MbmOutcome*> members;
    for (const MbmOutcome& o : outcomes)
      if (o.family == f) members.push_back(&o);
    rows.push_back(summarize(f, members));
  }
  for (const MbmOutcome& o : outcomes) all.push_back(&o);
  rows.push_back(summarize("all", all));
  return rows;
}

}  // namespace cosmos
