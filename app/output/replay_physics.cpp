// The replay scene's contact, constraint and floating-base content from a run document
// (replay_physics.hpp, worlds/RUN_FORMAT.md, replay_page/README.md).

#include "app/output/replay_physics.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/energy.hpp"
#include "core/floating_base.hpp"
#include "core/kinematics.hpp"

namespace cosmos {

namespace {

using json = nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kAxisNames[6] = {"x", "y", "z", "rx", "ry", "rz"};

// Rows of `key` for each of the n ticks.
const json& sampleRows(const json& samples, const char* key, std::size_t n) {
  const json& rows = samples.at(key);
  if (rows.size() < n)
    throw std::invalid_argument(std::to_string(rows.size()) + " rows for " + std::to_string(n) +
                                " samples");
  return rows;
}

ReplaySeries series(const std::string& name) { return {name, {}, -kInf, kInf}; }

// The origin of `frame` at tick k, from the scene's body poses.
ReplayPoint frameOrigin(const ReplayScene& scene, const Frame& frame, std::size_t k) {
  const ReplayPose& X = scene.bodies[static_cast<std::size_t>(frame.body)].poses[k];
  const auto& o = X.orientation;
  const Vector3 p =
      Eigen::Quaterniond(o[0], o[1], o[2], o[3]).toRotationMatrix() * frame.placement.p +
      Vector3(X.position[0], X.position[1], X.position[2]);
  return {p.x(), p.y(), p.z()};
}

void addContacts(ReplayScene& scene, const json& s, std::size_t n, std::string& element) {
  if (s.contains("contacts")) {
    element = "samples.contacts";
    const json& rows = sampleRows(s, "contacts", n);
    for (std::size_t k = 0; k < n; ++k) {
      std::vector<ReplayArrow>& tick = scene.contacts.emplace_back();
      for (const json& c : rows[k])
        tick.push_back({{c.at(2).get<double>(), c.at(3).get<double>(), c.at(4).get<double>()},
                        {c.at(5).get<double>(), c.at(6).get<double>(), c.at(7).get<double>()}});
    }
  }
  if (!s.contains("wrench") || !s.contains("force_target")) return;
  // Sensed (the first sensor's force, which the force goals close around) vs desired F_d on the
  // axes a force goal sets.
  element = "samples.wrench";
  const json& wrench = sampleRows(s, "wrench", n);
  element = "samples.force_target";
  const json& target = sampleRows(s, "force_target", n);
  ReplayPlot plot{"contact_force", "Contact force: sensed vs desired", "N", {}, {}, {}};
  for (int a = 0; a < 3; ++a) plot.series.push_back(series(std::string("sensed ") + kAxisNames[a]));
  for (int a = 0; a < 3; ++a) {
    bool set = false;
    for (std::size_t k = 0; k < n && !set; ++k) set = runNumber(target[k].at(a)) != 0.0;
    if (!set) continue;
    ReplaySeries& desired =
        plot.series.emplace_back(series(std::string("desired ") + kAxisNames[a]));
    for (std::size_t k = 0; k < n; ++k) desired.values.push_back(runNumber(target[k].at(a)));
  }
  for (std::size_t k = 0; k < n; ++k)
    for (int a = 0; a < 3; ++a) plot.series[a].values.push_back(runNumber(wrench[k].at(a)));
  scene.plots.push_back(std::move(plot));
}

void addConstraints(ReplayScene& scene, const json& run, const Model& model, std::size_t n,
                    std::string& element) {
  element = "constraints";
  struct Row {
    int constraint, axis;
  };
  std::vector<Row> rows;
  std::vector<const Frame*> frames;
  ReplayPlot plot{"constraint_force", "Constraint forces λ", "N, N·m", {}, {}, {}};
  for (const json& c : run.at("constraints")) {
    const std::string name = c.at("frame").get<std::string>();
    const int frame = model.frameIndex(name);
    if (frame < 0) throw std::invalid_argument("the frame '" + name + "' is not in the robot");
    frames.push_back(&model.frames[static_cast<std::size_t>(frame)]);
    const json& axes = c.at("axes");
    const json& p = c.at("position");
    ReplayConstraint drawn{
        name, {p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()}, {}};
    for (int a = 0; a < 6; ++a) {
      if (!axes.at(a).get<bool>()) continue;
      rows.push_back({static_cast<int>(frames.size()) - 1, a});
      plot.series.push_back(series(name + " " + kAxisNames[a]));
      if (a < 3) drawn.held[static_cast<std::size_t>(a)] = true;
    }
    scene.constraints.push_back(drawn);
  }
  element = "samples.constraint_force";
  const json& lambda = sampleRows(run.at("samples"), "constraint_force", n);
  for (std::size_t k = 0; k < n; ++k) {
    if (lambda[k].size() != rows.size())
      throw std::invalid_argument("sample " + std::to_string(k) + ": " +
                                  std::to_string(lambda[k].size()) + " forces for " +
                                  std::to_string(rows.size()) + " constraint rows");
    // The force rows of each constraint as one arrow at its frame's origin (moments are plotted).
    std::vector<ReplayArrow>& tick = scene.constraintForces.emplace_back();
    for (std::size_t c = 0; c < frames.size(); ++c)
      tick.push_back({frameOrigin(scene, *frames[c], k), {0.0, 0.0, 0.0}});
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const double x = runNumber(lambda[k][r]);
      plot.series[r].values.push_back(x);
      if (rows[r].axis < 3 && std::isfinite(x))
        tick[static_cast<std::size_t>(rows[r].constraint)]
            .force[static_cast<std::size_t>(rows[r].axis)] = x;
    }
  }
  scene.plots.push_back(std::move(plot));
}

// Kinetic energy ½ q̇ᵀ M q̇ (on a constrained run the constrained motion's T_c of the §IV study,
// the plant keeping P q̇ = q̇) and, on a floating base, the total momentum, from the recorded q, q̇.
void addEnergyAndMomentum(ReplayScene& scene, const json& s, const Model& model, std::size_t n,
                          bool momentum, std::string& element) {
  element = "samples.v";
  const json& qs = sampleRows(s, "q", n);
  const json& vs = sampleRows(s, "v", n);
  ReplayPlot energy{"kinetic_energy", "Kinetic energy", "J", {series("T")}, {}, {}};
  ReplayPlot linear{"momentum", "Total linear momentum", "kg·m/s", {}, {}, {}};
  ReplayPlot angular{
      "angular_momentum", "Total angular momentum (about the world origin)", "kg·m²/s", {}, {}, {}};
  for (int a = 0; a < 3; ++a) {
    linear.series.push_back(series(kAxisNames[a]));
    angular.series.push_back(series(kAxisNames[a]));
  }
  Data data(model);
  VectorX q(model.nq), v(model.nv);
  for (std::size_t k = 0; k < n; ++k) {
    for (int i = 0; i < model.nq; ++i) q[i] = runNumber(qs[k].at(i));
    for (int i = 0; i < model.nv; ++i) v[i] = runNumber(vs[k].at(i));
    forwardKinematics(model, data, q, v);
    energy.series[0].values.push_back(kineticEnergy(model, data, v));
    if (!momentum) continue;
    const Force h = spatialMomentum(model, data);
    for (int a = 0; a < 3; ++a) {
      linear.series[a].values.push_back(h[a]);
      angular.series[a].values.push_back(h[3 + a]);
    }
  }
  scene.plots.push_back(std::move(energy));
  if (!momentum) return;
  scene.plots.push_back(std::move(linear));
  scene.plots.push_back(std::move(angular));
}

}  // namespace

double runNumber(const json& x) { return x.is_null() ? kNaN : x.get<double>(); }

void addRunPhysics(ReplayScene& scene, const json& run, const Model& model, std::string& element) {
  const json& s = run.at("samples");
  const std::size_t n = scene.times.size();
  addContacts(scene, s, n, element);
  const bool constrained = run.contains("constraints") && !run.at("constraints").empty();
  if (constrained) addConstraints(scene, run, model, n, element);
  if (constrained || model.hasFloatingBase())
    addEnergyAndMomentum(scene, s, model, n, model.hasFloatingBase(), element);
}

}  // namespace cosmos
