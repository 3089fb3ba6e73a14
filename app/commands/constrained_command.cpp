#include "app/commands/constrained_command.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "app/output/format.hpp"
#include "core/controller_factory.hpp"
#include "core/energy.hpp"
#include "core/error.hpp"
#include "core/kinematics.hpp"
#include "core/simulator.hpp"

namespace cosmos {

namespace {
using nlohmann::json;

constexpr std::array<bool, 6> kX{true, false, false, false, false, false};
constexpr std::array<bool, 6> kY{false, true, false, false, false, false};

struct Setup {
  std::string law, label;
  bool passive = false;     ///< joint 3 without actuator
  bool constrained = true;  ///< end-effector x held
  bool twoTasks = false;    ///< x as secondary task instead of constrained
};

// The controller's configuration of the study: task y of the tip (and x second), gains K_P, K_D
// of mistry (29), τ_0 = 0 as in §IV.
ControllerConfig studyConfig(const Model& model, const ConstrainedStudyOptions& o, const Setup& s,
                             const PointConstraint& line) {
  ControllerConfig config;
  config.frame = line.frame;
  config.task = TaskType::Position;
  config.gains.Kp = Vector3::Constant(o.kp);
  config.gains.Kd = Vector3::Constant(o.kd);
  config.alpha = 0.0;
  config.Kqd = VectorX::Zero(model.nv);
  if (s.constrained) config.constrained.constraints = {line};
  if (s.passive) config.constrained.passiveJoints = {2};
  config.constrained.taskAxes = kY;
  if (s.twoTasks) config.constrained.secondaryAxes = kX;
  return config;
}

ConstrainedRun runLaw(const Model& model, const ConstrainedStudyOptions& o, const Setup& s,
                      const PointConstraint& line, const std::vector<Vector3>* fa) {
  const ControllerConfig config = studyConfig(model, o, s, line);
  PlantOptions po;
  po.dt = o.dt;
  // Semi-implicit Euler: one stage at the measured state, where (I − P) τ is pure constraint load,
  // so FA and FAR (and UACF) move alike to round-off (core/constraint.hpp); the projection after
  // each step holds the drift.
  po.integrator = Integrator::SemiImplicitEuler;
  po.viscousFriction = VectorX::Constant(model.nv, o.friction);
  po.limitEffort = false;  // the paper's arm has no torque limit
  po.constraints = config.constrained.constraints;
  po.passiveJoints = config.constrained.passiveJoints;
  Plant plant(model, po);
  const Vector3& q0 = s.twoTasks ? o.q0TwoTasks : o.q0;
  plant.reset(q0, VectorX::Zero(model.nv));
  const auto controller = makeController(s.law, model, config);
  controller->reset(q0, VectorX::Zero(model.nv));
  TaskReference ref;
  Data data(model);
  forwardKinematics(model, data, q0);
  ref.p = framePlacement(model, data, line.frame).p +
          Vector3(s.twoTasks ? o.secondaryShift : 0.0, -o.drop, 0.0);

  ConstrainedRun run;
  run.name = s.label;
  VectorX q(model.nq), v(model.nv), tau(model.nv);
  const long steps = std::lround(o.duration / o.dt);
  for (long k = 0; k <= steps; ++k) {
    plant.measure(q, v);
    forwardKinematics(model, data, q, v);
    const Vector3 p = framePlacement(model, data, line.frame).p;
    // T_c = ½ q̇ᵀ P M P q̇ (39) is the kinetic energy ½ q̇ᵀ M q̇ since the plant keeps P q̇ = q̇.
    const double energy = kineticEnergy(model, data, v);
    run.peakKineticEnergy = std::max(run.peakKineticEnergy, energy);
    if (s.constrained) {
      run.maxConstraintDrift =
          std::max(run.maxConstraintDrift, std::abs(p.x() - line.position.x()));
    }
    run.trajectory.push_back(q);
    if (fa != nullptr) {
      run.maxJointDifferenceFromFA =
          std::max(run.maxJointDifferenceFromFA,
                   (q - (*fa)[run.trajectory.size() - 1]).cwiseAbs().maxCoeff());
    }
    run.limitStops = plant.limitStops();
    run.finalTaskError = std::abs(p.y() - ref.p.y());
    run.finalSecondaryError = std::abs(p.x() - ref.p.x());
    if (k == steps) break;
    controller->updateCoefficients(q, v);
    if (controller->computeTorque(q, v, ref, VectorX(), tau) == ControlStatus::Singular) {
      ++run.singularTicks;
    }
    run.sumTorqueNorm += tau.norm() * o.dt;
    if (s.passive) run.maxPassiveTorque = std::max(run.maxPassiveTorque, std::abs(tau[2]));
    if (plant.step(tau) != StepStatus::Ok) {
      run.divergedAt = plant.time();  // the run ends here; the study goes on
      break;
    }
    if (s.constrained) {
      const double lambda = std::abs(plant.constraintForces()[0]);
      run.maxConstraintForce = std::max(run.maxConstraintForce, lambda);
      run.meanConstraintForce += lambda / static_cast<double>(steps);
    }
    if (k % o.sampleEvery == 0) {
      run.t.push_back(static_cast<double>(k) * o.dt);
      run.taskError.push_back(run.finalTaskError);
      run.lambda.push_back(s.constrained ? plant.constraintForces()[0] : 0.0);
      run.kineticEnergy.push_back(energy);
      run.passiveTorque.push_back(tau[2]);
    }
  }
  return run;
}

std::string diverged(const ConstrainedRun& r) {
  return r.divergedAt >= 0.0 ? "  DIVERGED at t = " + formatNumber(r.divergedAt) + " s" : "";
}

json runJson(const ConstrainedRun& r, bool twoTasks) {
  json j = {{"sum_torque_norm", r.sumTorqueNorm},
            {"final_task_error", r.finalTaskError},
            {"peak_kinetic_energy", r.peakKineticEnergy},
            {"max_passive_torque", r.maxPassiveTorque},
            {"singular_ticks", r.singularTicks},
            {"diverged_at", r.divergedAt >= 0.0 ? json(r.divergedAt) : json(nullptr)},
            {"limit_stops", r.limitStops},
            {"series",
             {{"t", r.t},
              {"task_error", r.taskError},
              {"kinetic_energy", r.kineticEnergy},
              {"passive_torque", r.passiveTorque}}}};
  if (twoTasks) {
    j["final_secondary_error"] = r.finalSecondaryError;
  } else {
    j["max_constraint_drift"] = r.maxConstraintDrift;
    j["max_joint_difference_from_FA"] = r.maxJointDifferenceFromFA;
    j["max_constraint_force"] = r.maxConstraintForce;
    j["mean_constraint_force"] = r.meanConstraintForce;
    j["series"]["constraint_force"] = r.lambda;
  }
  return j;
}
}  // namespace

ConstrainedStudy runConstrainedStudy(const Model& model, const ConstrainedStudyOptions& o) {
  const int tip = model.frameIndex("tip");
  if (model.nv != 3 || tip < 0) {
    throw LoadError(o.robot, 0, "robot", "the study needs a 3-joint planar arm with a frame 'tip'",
                    "use worlds/robots/planar3.urdf");
  }
  Data data(model);
  forwardKinematics(model, data, o.q0);
  PointConstraint line;
  line.frame = tip;
  line.axes = kX;
  line.position = framePlacement(model, data, tip).p;

  ConstrainedStudy study;
  const std::vector<Setup> setups = {{"fa", "FA", false},
                                     {"far", "FAR", false},
                                     {"uan", "UAN", true},
                                     {"uacf", "UACF", true},
                                     {"uapn", "UAPN", true}};
  for (const Setup& s : setups) {
    study.runs.push_back(
        runLaw(model, o, s, line, study.runs.empty() ? nullptr : &study.runs[0].trajectory));
  }
  study.farTorqueReduction = 1.0 - study.runs[1].sumTorqueNorm / study.runs[0].sumTorqueNorm;
  study.twoTasks.push_back(runLaw(model, o, {"fa", "FAuc", false, false, true}, line, nullptr));
  study.twoTasks.push_back(runLaw(model, o, {"uan", "UANuc", true, false, true}, line, nullptr));

  // Fig. 8: link 3 along x (q₁ + q₂ + q₃ = 0), so the constraint force at the tip, along x, has
  // no moment about joint 3. A posture with the tip at the start's x.
  study.figure8Posture = Vector3(1.2, -2.0, 0.8);
  forwardKinematics(model, data, study.figure8Posture);
  PointConstraint line8 = line;
  line8.position = framePlacement(model, data, tip).p;
  TaskReference ref;
  ref.p = line8.position - Vector3(0.0, o.drop, 0.0);
  VectorX tau(model.nv);
  const VectorX v = VectorX::Zero(model.nv);
  for (const Setup& s : setups) {
    const auto law = makeController(s.law, model, studyConfig(model, o, s, line8));
    law->reset(study.figure8Posture, v);
    const ControlStatus status = law->computeTorque(study.figure8Posture, v, ref, VectorX(), tau);
    study.figure8.emplace_back(s.label, status == ControlStatus::Singular ? "Singular" : "Ok");
  }
  return study;
}

std::string formatConstrainedStudy(const ConstrainedStudy& study) {
  std::ostringstream out;
  auto cell = [&out](const std::string& text) {
    out << text << std::string(text.size() < 13 ? 13 - text.size() : 1, ' ');
  };
  // ASCII heads so that the columns line up; units: N·m·s, m, J, N, N, N·m, m, rad, ticks.
  for (const char* head : {"law", "sum|tau|dt", "error", "peak_T_c", "max|lambda|", "mean|lambda|",
                           "max|tau_3|", "drift", "dq_vs_FA", "singular"}) {
    cell(head);
  }
  out << "\n";
  for (const ConstrainedRun& r : study.runs) {
    cell(r.name);
    for (double x : {r.sumTorqueNorm, r.finalTaskError, r.peakKineticEnergy, r.maxConstraintForce,
                     r.meanConstraintForce, r.maxPassiveTorque, r.maxConstraintDrift,
                     r.maxJointDifferenceFromFA}) {
      cell(formatNumber(x));
    }
    out << r.singularTicks << diverged(r) << "\n";
  }
  out << "FAR reduces Σ‖τ‖Δt by " << fixed(100.0 * study.farTorqueReduction, 1)
      << " % (mistry §IV: 30.0 %)\n";
  for (const ConstrainedRun& r : study.twoTasks) {
    out << r.name << ": primary error " << formatNumber(r.finalTaskError) << " m, secondary "
        << formatNumber(r.finalSecondaryError) << " m, peak T " << formatNumber(r.peakKineticEnergy)
        << " J, singular ticks " << r.singularTicks << ", joint stops " << r.limitStops
        << diverged(r) << "\n";
  }
  out << "Fig. 8 posture:";
  for (const auto& [law, status] : study.figure8) out << " " << law << " " << status;
  out << "\n";
  return out.str();
}

json constrainedStudyJson(const ConstrainedStudy& study, const ConstrainedStudyOptions& o) {
  json controllers = json::object();
  for (const ConstrainedRun& r : study.runs) controllers[r.name] = runJson(r, false);
  json twoTasks = json::object();
  for (const ConstrainedRun& r : study.twoTasks) twoTasks[r.name] = runJson(r, true);
  json figure8 = json::object();
  for (const auto& [law, status] : study.figure8) figure8[law] = status;
  const Vector3& q8 = study.figure8Posture;
  return {{"parameters",
           {{"q0", {o.q0[0], o.q0[1], o.q0[2]}},
            {"drop", o.drop},
            {"secondary_shift", o.secondaryShift},
            {"q0_two_tasks", {o.q0TwoTasks[0], o.q0TwoTasks[1], o.q0TwoTasks[2]}},
            {"duration", o.duration},
            {"dt", o.dt},
            {"friction", o.friction},
            {"kp", o.kp},
            {"kd", o.kd}}},
          {"controllers", controllers},
          {"far_torque_reduction", study.farTorqueReduction},
          {"two_task", twoTasks},
          {"figure8", {{"q", {q8[0], q8[1], q8[2]}}, {"status", figure8}}}};
}

}  // namespace cosmos
