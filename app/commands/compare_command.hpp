// `cosmos compare`: the controller comparison of nakanishi §6 in simulation — the nine benchmark
// tasks of §6.1 for the eight laws of §3 on a 7-DOF arm, with seeded model errors, reported in the
// layout of the paper's Tables 1 and 2.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "core/simulator.hpp"

namespace cosmos {

struct CompareOptions {
  std::string robot;                  ///< URDF of the arm (default: the bundled Panda)
  std::string frame = "panda_link8";  ///< operational frame
  VectorX home;                       ///< start posture (size nq); empty = a posture for the Panda
  double modelError = 0.0;            ///< s of ModelErrorSpec: controller-model errors per seed
  int seeds = 1;  ///< seeds 0 … seeds−1 of the model error and the noise; RMS = mean over them
  double dt = 1e-3;   ///< plant step [s]
  RateOptions rates;  ///< servo / coefficient rates (default: every tick)
  int jobs = 1;       ///< worker threads; the report does not depend on it
  /// The controllers' model (e.g. identified, `--model FILE`) instead of the plant's; the plant
  /// keeps the true one. Must have the plant's joints; excludes modelError.
  std::optional<Model> controlModel;
  /// Plant imperfections (core/simulator.hpp), 0 = none: actuator bandwidth [Hz], torque noise
  /// [N·m], sensor noise [rad], [rad/s] and measurement delay [s] (rounded to physics steps). With
  /// noisy or delayed sensors the errors are the true hand's (app/run/tracking.hpp).
  double actuatorBandwidth = 0.0, torqueNoise = 0.0, noiseQ = 0.0, noiseV = 0.0, delay = 0.0;
};

struct CompareReport {
  std::vector<std::string> tasks;        ///< the nine task names
  std::vector<std::string> controllers;  ///< the eight law names
  /// [task][controller]: mean over seeds.
  std::vector<std::vector<double>> rmsPosition, rmsOrientation;
  std::vector<std::vector<long>> saturations;  ///< summed over seeds
  std::vector<std::vector<int>> diverged;      ///< seeds whose run diverged
  double wallTime = 0.0;                       ///< [s]
};

/// Runs every task × controller × seed. `progress(done, total)` is called after each run.
CompareReport runComparison(const Model& plantModel, const CompareOptions& options,
                            const std::function<void(int, int)>& progress = {});

/// Tables 1 and 2 of nakanishi in plain text: rows tasks, columns controllers (1-8); best marked
/// with '*', second best with '+'; then the saturation counts.
std::string formatComparison(const CompareReport& report, const CompareOptions& options);

/// {"model_error", "gains", "tasks", "controllers", "rms_position", "rms_orientation",
///  "saturations"} as documented in README.md.
nlohmann::json comparisonJson(const CompareReport& report, const CompareOptions& options);

}  // namespace cosmos
