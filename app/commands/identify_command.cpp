#include "app/commands/identify_command.hpp"

#include <iostream>
#include <sstream>
#include <stdexcept>

#include "app/commands/identify_log.hpp"
#include "app/output/atomic_file.hpp"
#include "app/output/format.hpp"
#include "core/error.hpp"
#include "core/excitation.hpp"
#include "core/model_error.hpp"
#include "core/urdf.hpp"
#include "core/urdf_writer.hpp"

namespace cosmos {

namespace {

IdentifiedModel judge(const IdentifyReport& r, const IdentificationSamples& samples,
                      const VectorX& theta, const IdentifyOptions& options) {
  IdentifiedModel m;
  m.theta = theta;
  m.consistent = true;
  for (int i = 1; i <= r.layout.bodies; ++i) {
    m.bodies.push_back(
        checkConsistency(inertiaOfParameters(theta.segment<10>(r.layout.inertial(i)))));
    m.consistent = m.consistent && m.bodies.back().consistent();
  }
  std::mt19937 rng(options.seed + 2);  // the same configurations for both models
  m.minEigenvalueM = minInertiaEigenvalue(modelWithParameters(r.model, r.layout, theta),
                                          options.configurations, rng);
  m.rmsTorqueResidual = rmsTorqueResidual(r.model, r.layout, samples, theta);
  return m;
}

nlohmann::json modelJson(const IdentifyReport& r, const IdentifiedModel& m) {
  nlohmann::json bodies = nlohmann::json::array();
  for (int i = 1; i <= r.layout.bodies; ++i) {
    const Inertia Y = inertiaOfParameters(m.theta.segment<10>(r.layout.inertial(i)));
    const BodyConsistency& b = m.bodies[i - 1];
    bodies.push_back({{"link", r.model.bodyName[i]},
                      {"mass", Y.m},
                      {"first_moment", {Y.h.x(), Y.h.y(), Y.h.z()}},
                      {"mass_positive", b.massPositive},
                      {"inertia_positive", b.inertiaPositive},
                      {"triangle_inequality", b.triangle},
                      {"min_eigenvalue_pseudo_inertia", b.minPseudoInertiaEigenvalue}});
  }
  nlohmann::json joints = nlohmann::json::array();
  for (const int k : r.layout.jointDofs) {
    nlohmann::json j = {{"joint", r.model.jointName[r.model.bodyOfDof[k]]}};
    if (r.layout.viscous(k) >= 0) j["viscous"] = m.theta[r.layout.viscous(k)];
    if (r.layout.coulomb(k) >= 0) j["coulomb"] = m.theta[r.layout.coulomb(k)];
    if (r.layout.armature(k) >= 0) j["armature"] = m.theta[r.layout.armature(k)];
    joints.push_back(j);
  }
  return {{"consistent", m.consistent},
          {"min_eigenvalue_M", m.minEigenvalueM},
          {"rms_torque_residual",
           std::vector<double>(m.rmsTorqueResidual.data(),
                               m.rmsTorqueResidual.data() + m.rmsTorqueResidual.size())},
          {"bodies", bodies},
          {"joints", joints}};
}

std::string flags(const BodyConsistency& b) {
  return std::string(b.massPositive ? "m" : "-") + (b.inertiaPositive ? "I" : "-") +
         (b.triangle ? "T" : "-");
}

}  // namespace

IdentifyReport identifyRobot(const IdentifyOptions& options) {
  IdentifyReport r;
  r.model = loadUrdf(options.robot);
  if (r.model.hasFloatingBase()) {
    throw LoadError(options.robot, 0, "",
                    "identify needs a fixed-base arm; this URDF has a floating base",
                    "identify the arm with its base fixed (a URDF without the floating joint)");
  }
  r.layout = makeRegressorLayout(r.model, options.columns);
  IdentificationSamples samples;
  Model prior = r.model;
  std::mt19937 rng(options.seed);
  if (!options.data.empty()) {
    samples = loadIdentificationLog(options.data, r.model, {options.cutoff});
    r.source = options.data + ": " + std::to_string(samples.t.size()) + " samples at " +
               formatNumber(1.0 / (samples.t[1] - samples.t[0])) + " Hz, cutoff " +
               formatNumber(options.cutoff) + " Hz";
  } else {
    FourierTrajectory trajectory;
    try {
      trajectory = makeExcitation(r.model, r.layout, {}, rng);
    } catch (const std::invalid_argument& e) {
      throw LoadError(options.robot, 0, "--excite", e.what());
    }
    samples = simulateExcitation(r.model, trajectory, options.excite, options.rate, options.noise,
                                 {}, rng);
    r.excitationCondition = trajectory.conditionNumber;
    r.source = "excitation " + formatNumber(options.excite) + " s at " +
               formatNumber(options.rate) + " Hz, torque noise " + formatNumber(options.noise) +
               " N·m, seed " + std::to_string(options.seed);
  }
  checkSamplesIdentify(samples, r.model, r.layout,
                       options.data.empty() ? options.robot : options.data);
  if (options.priorError > 0.0) {
    std::mt19937 priorRng(options.seed + 1);
    prior = perturbModel(r.model, {options.priorError}, priorRng);
  }
  r.samples = samples.t.size();
  const NormalEquations normal = stackRegressor(r.model, r.layout, samples);
  const IdentificationOptions identification;
  r.subspace = identifiableSubspace(normal, identification.rankTolerance);
  const VectorX theta0 = modelParameters(prior, r.layout);
  const VectorX ols = solveLeastSquares(normal, r.subspace, theta0);
  r.projection = projectConsistent(normal, r.subspace, r.layout, ols, theta0, identification);
  r.ols = judge(r, samples, ols, options);
  r.projected = judge(r, samples, r.projection.theta, options);
  return r;
}

std::string formatIdentify(const IdentifyReport& r) {
  std::ostringstream s;
  s << "robot       " << r.model.name << " (" << r.model.sourceFile << "), " << r.model.nv
    << " joints, " << r.layout.columns << " parameters, " << r.subspace.rank
    << " identifiable (the rest keep the URDF's values)\n";
  s << "data        " << r.source << "\n";
  s << "condition   " << fixed(r.subspace.conditionNumber, 2)
    << " (stacked regressor, columns scaled to unit norm)";
  if (r.excitationCondition > 0.0) s << "; excitation period " << fixed(r.excitationCondition, 2);
  s << "\n\n";
  s << "body  link                     OLS m [kg]  mIT   projected m [kg]  mIT\n";
  for (int i = 1; i <= r.layout.bodies; ++i) {
    char line[160];
    std::snprintf(line, sizeof line, "%-5d %-24s %10.4f  %s   %16.4f  %s\n", i,
                  r.model.bodyName[i].c_str(), r.ols.theta[r.layout.inertial(i)],
                  flags(r.ols.bodies[i - 1]).c_str(), r.projected.theta[r.layout.inertial(i)],
                  flags(r.projected.bodies[i - 1]).c_str());
    s << line;
  }
  s << "(m: m > 0, I: I_c positive definite, T: triangle inequalities; - where it fails)\n\n";
  s << "consistent  OLS " << (r.ols.consistent ? "yes" : "no") << ", projected "
    << (r.projected.consistent ? "yes" : "no") << " (" << r.projection.iterations
    << " Newton steps, mean-square torque residual +" << formatNumber(r.projection.costIncrease)
    << " N²·m²)\n";
  s << "min eig M   OLS " << formatNumber(r.ols.minEigenvalueM) << ", projected "
    << formatNumber(r.projected.minEigenvalueM) << " kg·m² over the random configurations\n";
  s << "RMS τ error per joint [N·m], OLS / projected:\n";
  for (int k = 0; k < r.model.nv; ++k) {
    s << "  " << r.model.jointName[r.model.bodyOfDof[k]] << "  "
      << fixed(r.ols.rmsTorqueResidual[k], 4) << " / " << fixed(r.projected.rmsTorqueResidual[k], 4)
      << "\n";
  }
  return s.str();
}

nlohmann::json identifyJson(const IdentifyReport& r) {
  const VectorX& rms = r.projected.rmsTorqueResidual;
  return {{"robot", r.model.sourceFile},
          {"source", r.source},
          {"samples", r.samples},
          {"parameters", r.layout.columns},
          {"rank", r.subspace.rank},
          {"condition_number", r.subspace.conditionNumber},
          {"ols", modelJson(r, r.ols)},
          {"projected", modelJson(r, r.projected)},
          {"projection",
           {{"newton_steps", r.projection.iterations},
            {"converged", r.projection.converged},
            {"mean_square_residual_increase", r.projection.costIncrease}}},
          {"rms_torque_residual", std::vector<double>(rms.data(), rms.data() + rms.size())}};
}

int runIdentifyCommand(const IdentifyOptions& options, const std::string& out,
                       const std::string& report) {
  const IdentifyReport r = identifyRobot(options);
  std::cout << formatIdentify(r);
  writeFileAtomically(out, identifiedUrdf(r));
  std::cout << "wrote       " << out;
  if (!report.empty()) {
    writeFileAtomically(report, jsonText(identifyJson(r), 2) + "\n");
    std::cout << " and " << report;
  }
  std::cout << "\n";
  return r.projected.consistent ? 0 : 1;
}

std::string identifiedUrdf(const IdentifyReport& r) {
  const Model identified = modelWithParameters(r.model, r.layout, r.projected.theta);
  VectorX viscous = VectorX::Zero(r.model.nv);
  if (!r.layout.options.viscous) return urdfWithInertias(identified);
  for (const int k : r.layout.jointDofs) viscous[k] = r.projected.theta[r.layout.viscous(k)];
  return urdfWithInertias(identified, viscous);
}

}  // namespace cosmos
