// `cosmos constrained --html DIR`: the replay page of each of the five §IV runs (FA … UAPN), so
// that the study's motions can be watched: the arm, the tip's constraint (the paper's red line:
// the plane x = x₀ meets the arm's plane in it) with the constraint force at the tip, the target,
// and the study's time series as plots.

#include <filesystem>

#include "app/commands/constrained_command.hpp"
#include "app/output/replay.hpp"
#include "collision/collision_model.hpp"
#include "core/kinematics.hpp"

namespace cosmos {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The scene of one run at its samples (ConstrainedRun::t, every sampleEvery steps).
ReplayScene constrainedScene(const Model& model, const CollisionModel& collision,
                             const ConstrainedStudyOptions& o, const ConstrainedRun& run) {
  const int tip = model.frameIndex("tip");
  // ρ0 is unused here (no obstacle) but a scene needs one.
  ReplayScene scene = makeReplayScene(model, collision, 0.1, "mistry §IV — " + run.name);
  Data data(model);
  forwardKinematics(model, data, run.trajectory.front());
  const Vector3 start = framePlacement(model, data, tip).p;
  const Vector3 target = start - Vector3(0.0, o.drop, 0.0);
  scene.goals = {{"target", {target.x(), target.y(), target.z()}, std::nullopt, false}};
  scene.constraints = {{"tip", {start.x(), start.y(), start.z()}, {true, false, false}}};
  scene.plots = {
      {"task_error", "Task error |y − y_target|", "m", {{"error", {}, -kInf, kInf}}, {}, {}},
      {"constraint_force", "Constraint force λ", "N", {{"λ", {}, -kInf, kInf}}, {}, {}},
      {"kinetic_energy", "Kinetic energy T_c", "J", {{"T_c", {}, -kInf, kInf}}, {}, {}},
      {"passive_torque",
       "Torque on joint 3 (passive for UAN, UACF, UAPN)",
       "N·m",
       {{"τ3", {}, -kInf, kInf}},
       {},
       {}}};
  for (std::size_t j = 0; j < run.t.size(); ++j) {
    const std::size_t k = j * static_cast<std::size_t>(o.sampleEvery);
    if (k >= run.trajectory.size()) break;  // a diverged run: up to its last state
    forwardKinematics(model, data, run.trajectory[k]);
    scene.times.push_back(run.t[j]);
    for (int i = 0; i < model.nbodies; ++i) {
      const Eigen::Quaterniond q(data.oMi[i].R);
      const Vector3& p = data.oMi[i].p;
      scene.bodies[i].poses.push_back({{p.x(), p.y(), p.z()}, {q.w(), q.x(), q.y(), q.z()}});
    }
    const Vector3 p = framePlacement(model, data, tip).p;
    scene.endEffector.push_back({p.x(), p.y(), p.z()});
    scene.activeGoal.push_back(0);
    scene.pairs.emplace_back();
    scene.constraintForces.push_back({{{p.x(), p.y(), p.z()}, {run.lambda[j], 0.0, 0.0}}});
    const double values[] = {run.taskError[j], run.lambda[j], run.kineticEnergy[j],
                             run.passiveTorque[j]};
    for (std::size_t plot = 0; plot < scene.plots.size(); ++plot)
      scene.plots[plot].series[0].values.push_back(values[plot]);
  }
  return scene;
}

}  // namespace

std::vector<std::string> writeConstrainedReplays(const Model& model, const ConstrainedStudy& study,
                                                 const ConstrainedStudyOptions& o,
                                                 const std::string& dir) {
  const CollisionModel collision = loadCollisionModel(model, o.robot);
  std::filesystem::create_directories(dir);
  std::vector<std::string> pages;
  for (const ConstrainedRun& run : study.runs) {
    pages.push_back((std::filesystem::path(dir) / (run.name + ".html")).string());
    writeReplayHtml(constrainedScene(model, collision, o, run), pages.back());
  }
  return pages;
}

}  // namespace cosmos
