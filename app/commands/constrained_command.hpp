// `cosmos constrained [--json OUT.json]`: the §IV study of Mistry & Righetti 2011 in simulation.
// The 3-DOF planar arm (worlds/robots/planar3.urdf: equal 1 m, 1 kg links, zero gravity torque in
// its plane) with its end-effector x held on a line, task = end-effector y to a target 1 m lower,
// run for 2 s with each of the five laws FA, FAR, UAN, UACF, UAPN (core/mistry_controllers.hpp;
// joint 3 passive for the last three); then the unconstrained two-task example (Figs. 4-7: y
// primary, x secondary, fully actuated (21) and with joint 3 passive (22)) and the Fig. 8 posture
// where UACF is singular. The paper leaves the numbers unstated; the ones chosen here are the
// defaults of ConstrainedStudyOptions (doc/CONSTRAINED.md gives them with the sensitivity).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/model.hpp"

namespace cosmos {

struct ConstrainedStudyOptions {
  std::string robot;                     ///< URDF of the arm (default: the bundled planar3)
  Vector3 q0 = Vector3(1.0, 2.3, -0.8);  ///< start posture [rad]
  double drop = 1.0;                     ///< target below the start, y [m]
  double secondaryShift = 0.5;           ///< two-task example: target x shift [m]
  Vector3 q0TwoTasks = Vector3(-1.0, 1.9, 0.45);  ///< two-task example: start posture [rad]
  double duration = 2.0;                          ///< [s]
  double dt = 1e-3;       ///< plant and servo step [s] (semi-implicit Euler)
  double friction = 0.1;  ///< viscous joint friction [N·m·s/rad]
  double kp = 25.0;       ///< K_P of mistry (29) [1/s²]
  double kd = 10.0;       ///< K_D of mistry (29) [1/s]
  /// Samples kept for the time series (every `sampleEvery` steps).
  int sampleEvery = 10;
};

/// One run of one law.
struct ConstrainedRun {
  std::string name;                     ///< "FA", …, or "FAuc", "UANuc" for the two-task example
  double sumTorqueNorm = 0.0;           ///< Σ ‖τ‖ Δt [N·m·s]
  double finalTaskError = 0.0;          ///< |y − y_target| at the end [m]
  double peakKineticEnergy = 0;         ///< max T_c (39) [J]
  double maxPassiveTorque = 0;          ///< max |τ| the law put on the passive joint [N·m]
  double maxConstraintDrift = 0;        ///< max |x − x₀| of the end-effector [m]
  double maxJointDifferenceFromFA = 0;  ///< max_t ‖q − q_FA‖∞ [rad]
  double finalSecondaryError = 0;       ///< two-task example: final |x − x_target| [m]
  double maxConstraintForce = 0;        ///< max |λ| [N]
  double meanConstraintForce = 0;       ///< mean |λ| over the run [N]
  double divergedAt = -1.0;  ///< time the plant diverged and the run ended [s], −1 = never
  long singularTicks = 0;    ///< servo ticks with status Singular
  long limitStops = 0;       ///< joint-steps on a joint stop (core/simulator.hpp)
  /// Time series at the samples: t [s], |y − y_target| [m], λ [N], T_c [J], τ₃ [N·m].
  std::vector<double> t, taskError, lambda, kineticEnergy, passiveTorque;
  std::vector<Vector3> trajectory;  ///< q at every step [rad]
};

struct ConstrainedStudy {
  std::vector<ConstrainedRun> runs;      ///< FA, FAR, UAN, UACF, UAPN
  std::vector<ConstrainedRun> twoTasks;  ///< FAuc, UANuc
  double farTorqueReduction = 0.0;       ///< 1 − Σ‖τ_FAR‖ / Σ‖τ_FA‖
  /// The Fig. 8 posture (link 3 along x): each law's status there, "Ok" or "Singular".
  std::vector<std::pair<std::string, std::string>> figure8;
  Vector3 figure8Posture = Vector3::Zero();
};

ConstrainedStudy runConstrainedStudy(const Model& model, const ConstrainedStudyOptions& options);

/// The summary table, one line per law.
std::string formatConstrainedStudy(const ConstrainedStudy& study);

/// {"parameters", "controllers": {"FA": {"sum_torque_norm", "final_task_error",
/// "peak_kinetic_energy", "max_passive_torque", "max_constraint_drift",
/// "max_joint_difference_from_FA", "singular_ticks", "series": {…}}, …}, "far_torque_reduction",
/// "two_task": {"FAuc", "UANuc"}, "figure8": {…}}.
nlohmann::json constrainedStudyJson(const ConstrainedStudy& study,
                                    const ConstrainedStudyOptions& options);

/// The replay page of each of the five runs, DIR/FA.html … DIR/UAPN.html (constrained_replay.cpp):
/// the arm, the tip's constraint (drawn as the plane x = x₀) and its force λ, the target, and the
/// plots task error, λ, kinetic energy and joint 3's torque. DIR is created. Returns the paths.
std::vector<std::string> writeConstrainedReplays(const Model& model, const ConstrainedStudy& study,
                                                 const ConstrainedStudyOptions& options,
                                                 const std::string& dir);

}  // namespace cosmos
