#include "app/commands/dynamics_command.hpp"

#include <optional>

#include "core/aba.hpp"
#include "core/crba.hpp"
#include "core/data.hpp"
#include "core/error.hpp"
#include "core/floating_base.hpp"
#include "core/jacobian.hpp"
#include "core/kinematics.hpp"
#include "core/operational_space.hpp"
#include "core/rnea.hpp"

namespace cosmos {

namespace {
using nlohmann::json;

// states[i].key as a vector of `size` numbers; absent means zeros unless `required`.
VectorX readVector(const json& state, const char* key, int size, bool required,
                   const std::string& file, std::size_t index) {
  const std::string where = "states[" + std::to_string(index) + "]." + key;
  if (!state.contains(key)) {
    if (required) throw LoadError(file, 0, where, "missing");
    return VectorX::Zero(size);
  }
  const json& a = state.at(key);
  if (!a.is_array() || static_cast<int>(a.size()) != size) {
    throw LoadError(file, 0, where,
                    "expected an array of " + std::to_string(size) + " numbers, got " +
                        (a.is_array() ? std::to_string(a.size()) + " entries" : a.type_name()));
  }
  VectorX v(size);
  for (int k = 0; k < size; ++k) {
    if (!a[k].is_number()) {
      throw LoadError(file, 0, where + "[" + std::to_string(k) + "]", "not a number");
    }
    v[k] = a[k].get<double>();
  }
  if (!v.allFinite()) throw LoadError(file, 0, where, "contains a non-finite number");
  return v;
}

json toJson(const MatrixX& m) {
  if (m.cols() == 1) return json(std::vector<double>(m.data(), m.data() + m.size()));
  json rows = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    std::vector<double> row(m.cols());
    for (Eigen::Index c = 0; c < m.cols(); ++c) row[c] = m(r, c);
    rows.push_back(row);
  }
  return rows;
}
}  // namespace

json dynamicsReport(const Model& model, const std::string& frameName, const json& states,
                    const std::string& statesFile, bool generalized) {
  const int frame =
      frameName.empty() ? static_cast<int>(model.frames.size()) - 1 : model.frameIndex(frameName);
  if (frame < 0) {
    std::string names;
    for (const Frame& f : model.frames) names += (names.empty() ? "" : ", ") + f.name;
    throw LoadError(model.sourceFile, 0, "--frame", "no frame named '" + frameName + "'",
                    "frames: " + names);
  }
  if (!states.is_object() || !states.contains("states") || !states.at("states").is_array()) {
    throw LoadError(statesFile, 0, "", "expected an object {\"states\": [...]}");
  }
  if (generalized && !model.hasFloatingBase()) {
    throw LoadError(model.sourceFile, 0, "--generalized",
                    "the generalized Jacobian needs a floating base, and the robot has none",
                    "add --floating-base, or use a URDF whose root joint is floating");
  }
  std::optional<FloatingBase> floating;
  if (generalized) floating.emplace(model);
  Matrix6X Jstar(6, generalized ? model.nv - 6 : 0);
  Data data(model);
  OperationalSpace pose(model, frame, TaskType::Pose);
  OperationalSpace position(model, frame, TaskType::Position);
  Matrix6X J(6, model.nv);
  json results = json::array();
  const json& list = states.at("states");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const json& s = list[i];
    if (!s.is_object())
      throw LoadError(statesFile, 0, "states[" + std::to_string(i) + "]", "not an object");
    const VectorX q = readVector(s, "q", model.nq, true, statesFile, i);
    const VectorX qd = readVector(s, "qd", model.nv, false, statesFile, i);
    const VectorX qdd = readVector(s, "qdd", model.nv, false, statesFile, i);
    const VectorX tau = readVector(s, "tau", model.nv, false, statesFile, i);
    json r;
    r["M"] = toJson(crba(model, data, q));
    const VectorX g = computeGeneralizedGravity(model, data, q);
    r["g"] = toJson(g);
    r["c"] = toJson(nonLinearEffects(model, data, q, qd) - g);
    r["rnea"] = toJson(rnea(model, data, q, qd, qdd));
    r["aba"] = toJson(aba(model, data, q, qd, tau));
    computeDynamicCoefficients(model, data, q, qd);
    frameJacobian(model, data, frame, J);
    r["J"] = toJson(J);
    r["Jdot_qd"] = toJson(frameClassicalAcceleration(model, data, frame));
    computeOperationalSpace(model, data, pose);
    computeOperationalSpace(model, data, position);
    r["Lambda6"] = toJson(pose.Lambda);
    r["Lambda3"] = toJson(position.Lambda);
    r["singular_directions6"] = pose.singularDirections;
    r["singular_directions3"] = position.singularDirections;
    if (generalized) {
      // data.M is crba's at this q: J*_m = J_m − J_b H_b⁻¹ H_bm, H* (abiko (5, 7)).
      computeGeneralizedBaseJacobian(model, data, *floating);
      computeGeneralizedFrameJacobian(model, data, *floating, frame, Jstar);
      r["Jstar"] = toJson(Jstar);
      r["Hstar"] = toJson(computeGeneralizedInertia(model, data, *floating));
    }
    results.push_back(std::move(r));
  }
  return {{"robot", model.name}, {"frame", model.frames[frame].name}, {"results", results}};
}

}  // namespace cosmos
