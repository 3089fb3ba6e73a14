// `cosmos identify ROBOT.urdf --data LOG.csv | --excite SECONDS [--noise σ] --out MODEL.urdf
// [--report R.json] [--seed N]`: physically consistent identification of a robot's inertial and
// friction parameters (nakanishi Appendix B; core/identification.hpp) from a log
// (app/commands/identify_log.hpp) or from a simulated finite-Fourier excitation of the URDF's own
// dynamics (core/excitation.hpp). Writes the projected model as a URDF (core/urdf_writer.hpp),
// prints the fit, and reports OLS against projected.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/identification.hpp"

namespace cosmos {

struct IdentifyOptions {
  std::string robot;           ///< URDF: the prior (and, with excite, the simulated arm)
  std::string data;            ///< LOG.csv, or empty with excite > 0
  double excite = 0.0;         ///< seconds of simulated excitation [s]
  double noise = 0.0;          ///< σ of the simulated torque noise [N·m]
  double rate = 1000.0;        ///< simulated sampling rate [Hz]
  double cutoff = 10.0;        ///< log filter cutoff [Hz], 0 = none
  double priorError = 0.0;     ///< s: the prior's inertias scaled by factors in [1 − s, 1 + s]
  unsigned seed = 0;           ///< excitation, noise and prior draws; the 10⁴ test configurations
  int configurations = 10000;  ///< random q over which min eig M(q) is taken
  RegressorOptions columns;    ///< viscous always; Coulomb and armature on request
};

/// One identified parameter set, judged.
struct IdentifiedModel {
  VectorX theta;
  std::vector<BodyConsistency> bodies;  ///< per moving body
  bool consistent = false;              ///< every body
  double minEigenvalueM = 0.0;          ///< over the configurations [kg·m²]
  VectorX rmsTorqueResidual;            ///< per joint [N·m]
};

struct IdentifyReport {
  Model model;  ///< the URDF as loaded (the prior before priorError)
  RegressorLayout layout;
  std::string source;  ///< "LOG.csv: N samples at R Hz" or "excitation …"
  Eigen::Index samples = 0;
  IdentifiableSubspace subspace;
  double excitationCondition = 0.0;  ///< one period of the excitation (excite only)
  IdentifiedModel ols, projected;
  ProjectionResult projection;
};

/// Loads, identifies and judges. Throws LoadError for bad input (files, options, a log that
/// cannot identify the parameters).
IdentifyReport identifyRobot(const IdentifyOptions& options);
/// The fit as printed: condition number, the parameter table with OLS and projected consistency,
/// min eig M(q), RMS torque residual per joint.
std::string formatIdentify(const IdentifyReport& report);
/// {"robot", "source", "samples", "parameters", "rank", "condition_number", "ols": {...},
///  "projected": {...}, "rms_torque_residual": [...]} (doc/IDENTIFY.md).
nlohmann::json identifyJson(const IdentifyReport& report);
/// The identified model: the projected parameters in the robot's URDF.
std::string identifiedUrdf(const IdentifyReport& report);
/// The command: identifies, prints the fit, writes `out` (the URDF) and `report` (JSON, when not
/// empty) atomically. Returns 0, or 1 when the projected model is not consistent.
int runIdentifyCommand(const IdentifyOptions& options, const std::string& out,
                       const std::string& report);

}  // namespace cosmos
