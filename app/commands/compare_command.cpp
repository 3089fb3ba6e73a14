#include "app/commands/compare_command.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>
#include <thread>

#include "app/commands/parallel.hpp"
#include "app/run/posture_gains.hpp"
#include "app/run/tracking.hpp"
#include "core/controller_factory.hpp"
#include "core/crba.hpp"
#include "core/error.hpp"
#include "core/identification.hpp"
#include "core/jacobian.hpp"
#include "core/kinematics.hpp"
#include "core/model_error.hpp"
#include "core/trajectory.hpp"

namespace cosmos {

namespace {

// A posture of the Panda with the flange in front of the base, away from joint limits and
// singularities, from which the 0.225 m figure 8 in the y-z plane is comfortably reachable.
VectorX pandaHome() { return (VectorX(7) << 0.0, -0.3, 0.0, -2.0, 0.0, 1.7, 0.785).finished(); }

bool velocityLaw(const std::string& law) { return law.rfind("vel_", 0) == 0; }

// Seeds draw model errors and noise; without either every seed would give the same run.
int seedCount(const CompareOptions& o) {
  const bool random = o.modelError > 0.0 || o.torqueNoise > 0.0 || o.noiseQ > 0.0 || o.noiseV > 0.0;
  return random ? std::max(1, o.seeds) : 1;
}

// Gains of nakanishi §6.1. Task space: the paper's high / low settings per family, with footnote 4
// (controller 3's orientation gains K_o = 400, K_a = √400). Joint space: the paper's robot had PD
// gains giving a ≈ 200 ms rise time; here ω = 9 rad/s per joint on the diagonal of M at the home
// posture, critically damped — used by the velocity laws and as null-space gains of the laws
// without M pre-multiplication. With M pre-multiplication the paper's uniform 50 [1/s²] (and
// critical damping 2√50): ω = √50 (app/run/posture_gains.hpp).
ControllerConfig configFor(const std::string& law, const BenchmarkTask& task, const VectorX& Mdiag,
                           const VectorX& home, int frame, const RateOptions& rates,
                           double servoPeriod) {
  ControllerConfig c;
  c.frame = frame;
  c.task = task.orientation ? TaskType::Pose : TaskType::Position;
  c.gains =
      nakanishiGains(task.gains, velocityLaw(law) ? GainLaw::Velocity : GainLaw::Acceleration);
  if (law == "acc_hsu" && task.orientation) {
    c.gains.Ko = Vector3::Constant(task.gains == GainSetting::High ? 400.0 : 200.0);
    c.gains.Ka = c.gains.Ko.cwiseSqrt();
  }
  c.qRest = home;
  c.alpha = 1.0;
  c.servoPeriod = servoPeriod;
  c.velocityProducts = rates.holdsCoefficients();
  setPostureGains(law, Mdiag, accelerationNullSpace(law) ? std::sqrt(50.0) : 9.0, c);
  return c;
}

// Marks the smallest entry of a row with '*' and the second smallest with '+'.
std::vector<std::string> markRow(const std::vector<double>& row, const std::vector<int>& diverged) {
  std::vector<int> order(row.size());
  for (std::size_t k = 0; k < row.size(); ++k) order[k] = static_cast<int>(k);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const double va = diverged[a] ? INFINITY : row[a], vb = diverged[b] ? INFINITY : row[b];
    return va < vb;
  });
  std::vector<std::string> cells(row.size());
  for (std::size_t k = 0; k < row.size(); ++k) {
    std::ostringstream s;
    if (diverged[k]) {
      s << "diverged";
    } else {
      s << std::fixed << std::setprecision(4) << row[k];
      if (static_cast<int>(k) == order[0]) s << '*';
      if (row.size() > 1 && static_cast<int>(k) == order[1]) s << '+';
    }
    cells[k] = s.str();
  }
  return cells;
}

}  // namespace

CompareReport runComparison(const Model& plantModel, const CompareOptions& options,
                            const std::function<void(int, int)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  const int frame = plantModel.frameIndex(options.frame);
  const VectorX home = options.home.size() == plantModel.nq ? options.home : pandaHome();
  Data data(plantModel);
  forwardKinematics(plantModel, data, home);
  const SE3 X = framePlacement(plantModel, data, frame);
  const std::vector<BenchmarkTask> tasks = nakanishiTasks(X.p, Eigen::Quaterniond(X.R));
  const VectorX Mdiag = crba(plantModel, data, home).diagonal();
  Matrix6X J(6, plantModel.nv);
  computeFrameJacobian(plantModel, data, home, frame, J);
  const MatrixX JposPinv = J.topRows<3>().completeOrthogonalDecomposition().pseudoInverse();
  const MatrixX JposePinv = MatrixX(J).completeOrthogonalDecomposition().pseudoInverse();
  const double servoPeriod =
      options.rates.servoRate > 0 ? 1.0 / options.rates.servoRate : options.dt;

  CompareReport report;
  report.controllers = nakanishiControllerNames();
  const std::size_t nc = report.controllers.size();
  for (const BenchmarkTask& t : tasks) report.tasks.push_back(t.name);
  report.rmsPosition.assign(tasks.size(), std::vector<double>(nc, 0.0));
  report.rmsOrientation.assign(tasks.size(), std::vector<double>(nc, 0.0));
  report.saturations.assign(tasks.size(), std::vector<long>(nc, 0));
  report.diverged.assign(tasks.size(), std::vector<int>(nc, 0));

  PlantOptions plantOptions;
  plantOptions.dt = options.dt;
  plantOptions.actuatorBandwidth = options.actuatorBandwidth;
  plantOptions.torqueNoise = options.torqueNoise;
  plantOptions.noiseQ = options.noiseQ;
  plantOptions.noiseV = options.noiseV;
  plantOptions.delaySteps = static_cast<int>(std::lround(options.delay / options.dt));
  const int seeds = seedCount(options);
  std::vector<Model> controllerModels;
  for (int seed = 0; seed < seeds && !options.controlModel; ++seed) {
    std::mt19937 rng(static_cast<unsigned>(seed));
    controllerModels.push_back(perturbModel(plantModel, {options.modelError}, rng));
  }
  if (options.controlModel) {
    const Model& m = *options.controlModel;
    if (!sameKinematics(plantModel, m) || options.modelError > 0.0) {
      throw LoadError(m.sourceFile, 0, "--model",
                      options.modelError > 0.0
                          ? "a control model and --model-error exclude each other"
                          : "its joints differ from the plant's (" + plantModel.sourceFile + ")",
                      "identify the control model from the same URDF");
    }
    controllerModels.push_back(m);
  }
  // Start on the reference: at the home posture moving with ẋ_d(0) (the figure 8 starts at
  // speed), q̇₀ = J⁺ ẋ_d(0), with ω_d(0) = 0 for the orientation tasks.
  std::vector<VectorX> v0;
  for (const BenchmarkTask& task : tasks) {
    const TaskReference r0 = task.trajectory.at(0.0);
    v0.push_back(task.orientation ? VectorX(JposePinv * (Vector6() << r0.pd, r0.w).finished())
                                  : VectorX(JposPinv * r0.pd));
  }
  // Every (seed, task, controller) run is independent: workers take them in turn, each with its
  // own plant and controllers (one Data per thread); results are summed afterwards in a fixed
  // order, so the report does not depend on the number of jobs.
  const int total = seeds * static_cast<int>(tasks.size() * nc);
  std::vector<TrackingResult> results(total);
  parallelFor(
      total, options.jobs,
      [&](int job) {
        const int seed = job / static_cast<int>(tasks.size() * nc);
        const std::size_t ti = (job / nc) % tasks.size();
        const std::size_t ci = job % nc;
        const std::string& law = report.controllers[ci];
        const auto controller = makeController(
            law, controllerModels[options.controlModel ? 0 : seed],
            configFor(law, tasks[ti], Mdiag, home, frame, options.rates, servoPeriod));
        PlantOptions seeded = plantOptions;
        seeded.seed = static_cast<std::uint64_t>(seed);
        Plant plant(plantModel, seeded);
        plant.reset(home, v0[ti]);
        results[job] = trackTrajectory(plant, *controller, tasks[ti].trajectory, options.rates);
      },
      progress);
  for (int job = 0; job < total; ++job) {
    const std::size_t ti = (job / nc) % tasks.size();
    const std::size_t ci = job % nc;
    const TrackingResult& r = results[job];
    report.rmsPosition[ti][ci] += r.rmsPosition / seeds;
    report.rmsOrientation[ti][ci] += r.rmsOrientation / seeds;
    report.saturations[ti][ci] += r.saturations;
    report.diverged[ti][ci] += r.diverged ? 1 : 0;
  }
  report.wallTime = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

std::string formatComparison(const CompareReport& report, const CompareOptions& options) {
  std::ostringstream s;
  // "task  (1)  (2) …", one column per controller.
  auto header = [&](const char* title) {
    s << title << "\n" << std::left << std::setw(22) << "task";
    for (std::size_t c = 0; c < report.controllers.size(); ++c) {
      std::string column = std::to_string(c + 1);
      column.insert(0, 1, '(');
      column.push_back(')');
      s << std::right << std::setw(11) << column;
    }
    s << "\n";
  };
  auto table = [&](const char* title, const std::vector<std::vector<double>>& values,
                   bool orientationOnly) {
    header(title);
    for (std::size_t t = 0; t < report.tasks.size(); ++t) {
      const bool hasOrientation = report.tasks[t].find("orient") != std::string::npos;
      if (orientationOnly && !hasOrientation) continue;
      s << std::left << std::setw(22) << report.tasks[t];
      for (const std::string& cell : markRow(values[t], report.diverged[t])) {
        s << std::right << std::setw(11) << cell;
      }
      s << "\n";
    }
    s << "\n";
  };
  s << "Controllers: ";
  for (std::size_t c = 0; c < report.controllers.size(); ++c) {
    s << "(" << c + 1 << ") " << report.controllers[c]
      << (c + 1 < report.controllers.size() ? ", " : "\n");
  }
  if (options.controlModel) {
    s << "Control model " << options.controlModel->sourceFile << "; * best, + second best\n";
  } else {
    s << "Model error s = " << options.modelError << " (seeds: " << seedCount(options)
      << "); * best, + second best\n";
  }
  s << "Plant: actuator bandwidth " << options.actuatorBandwidth << " Hz (0 = ideal), torque noise "
    << options.torqueNoise << " N·m, sensor noise " << options.noiseQ << " rad / " << options.noiseV
    << " rad/s, delay " << options.delay << " s\n\n";
  table("Table 1. RMS position error [m]", report.rmsPosition, false);
  table("Table 2. RMS orientation error ‖e_o‖", report.rmsOrientation, true);
  header("Torque saturations (joint-ticks)");
  for (std::size_t t = 0; t < report.tasks.size(); ++t) {
    s << std::left << std::setw(22) << report.tasks[t];
    for (long n : report.saturations[t]) s << std::right << std::setw(11) << n;
    s << "\n";
  }
  s << "\nwall time " << std::fixed << std::setprecision(1) << report.wallTime << " s\n";
  return s.str();
}

nlohmann::json comparisonJson(const CompareReport& report, const CompareOptions& options) {
  nlohmann::json rp, ro, sat;
  for (std::size_t t = 0; t < report.tasks.size(); ++t) {
    for (std::size_t c = 0; c < report.controllers.size(); ++c) {
      const bool diverged = report.diverged[t][c] > 0;
      rp[report.tasks[t]][report.controllers[c]] =
          diverged ? nlohmann::json(nullptr) : nlohmann::json(report.rmsPosition[t][c]);
      ro[report.tasks[t]][report.controllers[c]] =
          diverged ? nlohmann::json(nullptr) : nlohmann::json(report.rmsOrientation[t][c]);
      sat[report.tasks[t]][report.controllers[c]] = report.saturations[t][c];
    }
  }
  const TaskGains vh = nakanishiGains(GainSetting::High, GainLaw::Velocity);
  const TaskGains ah = nakanishiGains(GainSetting::High, GainLaw::Acceleration);
  nlohmann::json gains = {
      {"velocity_high", {{"Kp", vh.Kp.x()}, {"Ko", vh.Ko.x()}}},
      {"acceleration_high",
       {{"Kp", ah.Kp.x()}, {"Kd", ah.Kd.x()}, {"Ko", ah.Ko.x()}, {"Ka", ah.Ka.x()}}},
      {"low", "high / 2 (K_d = sqrt(K_p), K_a = sqrt(K_o))"},
  };
  return {{"model_error", options.modelError},
          {"control_model", options.controlModel ? nlohmann::json(options.controlModel->sourceFile)
                                                 : nlohmann::json(nullptr)},
          {"seeds", seedCount(options)},
          {"plant",
           {{"actuator_bandwidth", options.actuatorBandwidth},
            {"torque_noise", options.torqueNoise},
            {"sensor_noise", {options.noiseQ, options.noiseV}},
            {"delay", options.delay}}},
          {"gains", gains},
          {"tasks", report.tasks},
          {"controllers", report.controllers},
          {"rms_position", rp},
          {"rms_orientation", ro},
          {"saturations", sat}};
}

}  // namespace cosmos
