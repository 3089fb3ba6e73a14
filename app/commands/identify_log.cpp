#include "app/commands/identify_log.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "app/output/format.hpp"
#include "core/error.hpp"

namespace cosmos {

namespace {

// Second-order Butterworth low-pass at fc for sampling rate fs (bilinear transform with
// prewarping), run forward then backward over each row of X: zero phase, |H|² of fourth order.
void filterZeroPhase(MatrixX& X, double fc, double fs) {
  const double K = std::tan(M_PI * fc / fs);
  const double norm = 1.0 / (1.0 + std::sqrt(2.0) * K + K * K);
  const double b0 = K * K * norm, b1 = 2.0 * b0, b2 = b0;
  const double a1 = 2.0 * (K * K - 1.0) * norm, a2 = (1.0 - std::sqrt(2.0) * K + K * K) * norm;
  const Eigen::Index N = X.cols();
  auto pass = [&](auto index) {
    for (Eigen::Index r = 0; r < X.rows(); ++r) {
      // Started at steady state on the first sample: a constant signal passes unchanged.
      double x1 = X(r, index(0)), x2 = x1, y1 = x1, y2 = x1;
      for (Eigen::Index k = 0; k < N; ++k) {
        const double x = X(r, index(k));
        const double y = b0 * x + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
        x2 = x1;
        x1 = x;
        y2 = y1;
        y1 = y;
        X(r, index(k)) = y;
      }
    }
  };
  pass([](Eigen::Index k) { return k; });
  pass([N](Eigen::Index k) { return N - 1 - k; });
}

// (x_{k+1} − x_{k−1}) / 2Δt, one-sided at the ends (which are dropped later).
MatrixX centralDifference(const MatrixX& X, double dt) {
  const Eigen::Index N = X.cols();
  MatrixX D(X.rows(), N);
  for (Eigen::Index k = 1; k + 1 < N; ++k) D.col(k) = (X.col(k + 1) - X.col(k - 1)) / (2.0 * dt);
  D.col(0) = (X.col(1) - X.col(0)) / dt;
  D.col(N - 1) = (X.col(N - 1) - X.col(N - 2)) / dt;
  return D;
}

}  // namespace

IdentificationSamples loadIdentificationLog(const std::string& path, const Model& model,
                                            const LogOptions& options) {
  std::ifstream in(path);
  if (!in) throw LoadError(path, 0, "", std::string("cannot open file: ") + std::strerror(errno));
  const int n = model.nv;
  const std::string layouts = "expected " + std::to_string(1 + 2 * n) + " (t, q, tau) or " +
                              std::to_string(1 + 3 * n) + " (t, q, qd, tau) for the " +
                              std::to_string(n) + " joints of " + model.sourceFile;
  std::vector<std::vector<double>> rows;
  std::vector<int> lines;
  int columns = 0;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    std::vector<double> values;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const char* text = cells[c].c_str();
      char* end = nullptr;
      const double x = std::strtod(text, &end);
      while (*end == ' ' || *end == '\t') ++end;
      const bool numeric = end != text && *end == '\0';
      if (!numeric && rows.empty() && values.empty()) break;  // the header line
      if (!numeric || !std::isfinite(x)) {
        throw LoadError(path, number, "column " + std::to_string(c + 1),
                        "'" + cells[c] + "' is not a finite number");
      }
      values.push_back(x);
    }
    if (values.empty()) continue;
    const int count = static_cast<int>(values.size());
    if (count != 1 + 2 * n && count != 1 + 3 * n) {
      throw LoadError(path, number, "row", std::to_string(count) + " columns; " + layouts,
                      "a column per joint of the URDF, in its joint order");
    }
    if (columns != 0 && count != columns) {
      throw LoadError(path, number, "row",
                      std::to_string(count) + " columns after rows of " + std::to_string(columns));
    }
    columns = count;
    if (!rows.empty() && !(values[0] > rows.back()[0])) {
      throw LoadError(path, number, "t",
                      "time " + formatNumber(values[0]) + " s does not increase (previous row " +
                          formatNumber(rows.back()[0]) + " s)");
    }
    rows.push_back(std::move(values));
    lines.push_back(number);
  }
  const Eigen::Index N = static_cast<Eigen::Index>(rows.size());
  if (N < 3) {
    throw LoadError(path, 0, "", std::to_string(N) + " rows of data; at least 3 are needed");
  }
  const double dt = (rows.back()[0] - rows.front()[0]) / static_cast<double>(N - 1);
  for (Eigen::Index k = 1; k < N; ++k) {
    const double step = rows[k][0] - rows[k - 1][0];
    if (std::abs(step - dt) > 0.01 * dt) {
      throw LoadError(path, lines[k], "t",
                      "time step " + formatNumber(step) + " s differs from the mean step " +
                          formatNumber(dt) + " s by more than 1 %",
                      "resample the log to a uniform rate");
    }
  }
  const double rate = 1.0 / dt;
  if (options.cutoff < 0.0 || options.cutoff >= 0.5 * rate) {
    throw LoadError(path, 0, "--cutoff",
                    formatNumber(options.cutoff) + " Hz must be in [0, " +
                        formatNumber(0.5 * rate) + ") Hz, below half the log's sampling rate");
  }
  const bool velocity = columns == 1 + 3 * n;
  MatrixX q(n, N), v(n, N), tau(n, N);
  VectorX t(N);
  for (Eigen::Index k = 0; k < N; ++k) {
    t[k] = rows[k][0];
    for (int j = 0; j < n; ++j) {
      q(j, k) = rows[k][1 + j];
      if (velocity) v(j, k) = rows[k][1 + n + j];
      tau(j, k) = rows[k][columns - n + j];
    }
  }
  if (options.cutoff > 0.0) {
    filterZeroPhase(q, options.cutoff, rate);
    filterZeroPhase(tau, options.cutoff, rate);
    if (velocity) filterZeroPhase(v, options.cutoff, rate);
  }
  if (!velocity) v = centralDifference(q, dt);
  const MatrixX a = centralDifference(v, dt);
  const Eigen::Index drop =
      options.cutoff > 0.0 ? static_cast<Eigen::Index>(std::ceil(2.0 / options.cutoff * rate)) : 1;
  const Eigen::Index kept = N - 2 * drop;
  if (kept < 1) {
    throw LoadError(path, 0, "",
                    std::to_string(N) + " rows: none left after dropping " + std::to_string(drop) +
                        " at each end for the filter's start-up",
                    "log longer or raise --cutoff");
  }
  IdentificationSamples samples;
  samples.t = t.segment(drop, kept);
  samples.q = q.middleCols(drop, kept);
  samples.v = v.middleCols(drop, kept);
  samples.a = a.middleCols(drop, kept);
  samples.tau = tau.middleCols(drop, kept);
  return samples;
}

void checkSamplesIdentify(const IdentificationSamples& samples, const Model& model,
                          const RegressorLayout& layout, const std::string& source) {
  const Eigen::Index equations = samples.tau.size();
  if (equations < layout.columns) {
    throw LoadError(source, 0, "",
                    std::to_string(samples.t.size()) + " samples × " + std::to_string(model.nv) +
                        " joints = " + std::to_string(equations) + " torque equations for " +
                        std::to_string(layout.columns) + " parameters",
                    "log more samples");
  }
  std::string still;
  int count = 0;
  for (int i = 1; i < model.nbodies; ++i) {
    for (int k = model.idxV[i]; k < model.idxV[i] + model.nvJoint[i]; ++k) {
      const int iq = model.idxQ[i] + (k - model.idxV[i]);
      const double range = samples.q.row(iq).maxCoeff() - samples.q.row(iq).minCoeff();
      if (range >= 1e-4) continue;
      still += (still.empty() ? "'" : ", '") + model.jointName[i] + "'";
      ++count;
    }
  }
  if (!still.empty()) {
    throw LoadError(source, 0, "",
                    (count == 1 ? "joint " : "joints ") + still +
                        (count == 1 ? " never moves" : " never move") +
                        " (peak-to-peak below 1e-4): the parameters only motion there excites "
                        "cannot be identified",
                    "move every joint during the log");
  }
}

}  // namespace cosmos
