// The constraint keys of a world file (world_constraints.hpp, worlds/SCHEMA.md).
#include "app/world/world_constraints.hpp"

#include <algorithm>

#include <Eigen/SVD>

#include "app/output/format.hpp"
#include "app/world/world_parser.hpp"
#include "core/controller_factory.hpp"
#include "core/crba.hpp"
#include "core/jacobian.hpp"
#include "core/kinematics.hpp"
#include "core/operational_points.hpp"
#include "core/pseudo_inverse.hpp"

namespace cosmos {

namespace {

const std::array<std::string, 6> kDirections{"x", "y", "z", "rx", "ry", "rz"};

// The rows of a task's Jacobian as PointConstraint axes: Orientation has the rotations only.
int axisOfRow(TaskType task, int row) { return task == TaskType::Orientation ? row + 3 : row; }

}  // namespace

std::string constrainedLawFor(const std::string& law) {
  if (law == "khatib" || law == "gauss") return "fa";
  const auto& mistry = mistryControllerNames();
  return std::find(mistry.begin(), mistry.end(), law) != mistry.end() ? law : "";
}

std::vector<ConstraintSpec> parseConstraints(const WorldNode& node, Problems& problems) {
  std::vector<ConstraintSpec> specs;
  if (!node.isSequence()) {
    problems.add(node.where, "constraints: expected a list of constraints, got " + node.describe());
    return specs;
  }
  for (std::size_t k = 0; k < node.items.size(); ++k) {
    MapReader r(node.items[k], "constraints[" + std::to_string(k) + "]", problems);
    ConstraintSpec c;
    c.at = node.items[k].where;
    if (const WorldNode* f = r.require("frame")) {
      readString(*f, r.path("frame"), problems, c.frame);
      c.frameAt = f->where;
    }
    if (const WorldNode* d = r.require("directions")) {
      if (!d->isSequence() || d->items.empty()) {
        problems.add(d->where, r.path("directions") +
                                   ": expected a list of x, y, z, rx, ry, rz, got " +
                                   d->describe());
      }
      for (const WorldNode& item : d->items) {
        std::string name;
        if (!readString(item, r.path("directions"), problems, name)) continue;
        const auto it = std::find(kDirections.begin(), kDirections.end(), name);
        if (it == kDirections.end()) {
          problems.add(item.where, r.path("directions") + ": unknown direction '" + name +
                                       "' (known: x, y, z, rx, ry, rz)");
        } else if (c.axes[static_cast<std::size_t>(it - kDirections.begin())]) {
          problems.add(item.where, r.path("directions") + ": '" + name + "' is given twice");
        } else {
          c.axes[static_cast<std::size_t>(it - kDirections.begin())] = true;
        }
      }
    }
    if (const WorldNode* w = r.get("where")) {
      std::vector<double> v;
      if (readNumbers(*w, r.path("where"), problems, v, 3)) c.where = Vector3(v[0], v[1], v[2]);
      c.whereAt = w->where;
    }
    world_detail::Parser P(problems, "");
    P.number(r, "from", c.from, world_detail::Bound::NonNegative, "[s]");
    if (P.number(r, "until", c.until, world_detail::Bound::NonNegative, "[s]") &&
        !(c.from < c.until)) {
      problems.add(r.get("until")->where, r.path("until") + ": must be later than from (" +
                                              formatNumber(c.from) + " s), got " +
                                              formatNumber(c.until) + " s");
    }
    specs.push_back(c);
  }
  return specs;
}

PassiveSpec parsePassive(const WorldNode& node, Problems& problems) {
  PassiveSpec p;
  p.where = node.where;
  if (!node.isSequence()) {
    problems.add(node.where,
                 "robot.passive: expected a list of joint names, got " + node.describe());
    return p;
  }
  for (const WorldNode& item : node.items) {
    std::string name;
    if (!readString(item, "robot.passive", problems, name)) continue;
    p.joints.push_back(name);
    p.at.push_back(item.where);
  }
  return p;
}

std::vector<PointConstraint> makeConstraints(const Model& model,
                                             const std::vector<ConstraintSpec>& specs,
                                             const VectorX& q0) {
  Data data(model);
  forwardKinematics(model, data, q0);
  std::vector<PointConstraint> constraints;
  for (const ConstraintSpec& s : specs) {
    PointConstraint c;
    c.frame = model.frameIndex(s.frame);
    c.axes = s.axes;
    const SE3 X = framePlacement(model, data, c.frame);
    c.position = s.where.value_or(X.p);
    c.orientation = Eigen::Quaterniond(X.R);
    c.from = s.from;
    c.until = s.until;
    c.anchorOnActivation = !s.where && !s.activeAtStart();
    constraints.push_back(c);
  }
  return constraints;
}

std::vector<int> passiveIndices(const Model& model, const std::vector<std::string>& joints) {
  std::vector<int> indices;
  for (const std::string& name : joints) {
    const auto it = std::find(model.jointName.begin() + 1, model.jointName.end(), name);
    if (it == model.jointName.end()) continue;
    const auto body = static_cast<std::size_t>(it - model.jointName.begin());
    for (int k = 0; k < model.nvJoint[body]; ++k) indices.push_back(model.idxV[body] + k);
  }
  return indices;
}

std::array<bool, 6> freeTaskAxes(TaskType task, int frame,
                                 const std::vector<PointConstraint>& constraints) {
  std::array<bool, 6> rows{};
  for (int r = 0; r < taskRows(task); ++r) {
    rows[r] = true;
    for (const PointConstraint& c : constraints) {
      if (holdsTaskRow(c, frame, task, r)) rows[r] = false;
    }
  }
  return rows;
}

void checkConstraints(const Model& model, int frame, TaskType task, const VectorX& q0,
                      const VectorX& q0Range, const std::vector<ConstraintSpec>& specs,
                      const PassiveSpec& passive, const SourceLocation& robotAt,
                      Problems& problems) {
  bool known = true;
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const ConstraintSpec& s = specs[k];
    // Without a frame or a direction the problem is already reported; nothing to check at q0.
    if (s.frame.empty() || std::none_of(s.axes.begin(), s.axes.end(), [](bool a) { return a; })) {
      known = false;
      continue;
    }
    if (model.frameIndex(s.frame) >= 0) continue;
    std::vector<std::string> names;
    for (const Frame& f : model.frames) names.push_back(f.name);
    const std::string guess = closestMatch(s.frame, names);
    problems.add(s.frameAt, "constraints[" + std::to_string(k) +
                                "].frame: the URDF has no frame '" + s.frame + "'" +
                                (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
    known = false;
  }
  const std::vector<int> passiveJoints = passiveIndices(model, passive.joints);
  for (std::size_t k = 0; k < passive.joints.size(); ++k) {
    const auto it =
        std::find(model.jointName.begin() + 1, model.jointName.end(), passive.joints[k]);
    if (it != model.jointName.end()) continue;
    const std::vector<std::string> names(model.jointName.begin() + 1, model.jointName.end());
    const std::string guess = closestMatch(passive.joints[k], names);
    problems.add(passive.at[k], "robot.passive: the URDF has no joint '" + passive.joints[k] + "'" +
                                    (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
    known = false;
  }
  if (!known || frame < 0 || q0.size() != model.nq) return;
  // Only the constraints acting at t = 0 bind the start; the others are made later.
  std::vector<ConstraintSpec> atStart;
  for (const ConstraintSpec& s : specs) {
    if (s.activeAtStart()) atStart.push_back(s);
  }
  const std::vector<PointConstraint> constraints = makeConstraints(model, atStart, q0);
  // The start on each constraint given a place: φ of core/constraint.hpp at q0.
  Data data(model);
  forwardKinematics(model, data, q0);
  for (std::size_t k = 0, i = 0; k < specs.size(); ++k) {
    if (!specs[k].activeAtStart()) continue;
    const PointConstraint& held = constraints[i++];
    if (!specs[k].where) continue;
    if (!q0Range.isZero()) {
      problems.add(specs[k].whereAt, "constraints[" + std::to_string(k) +
                                         "].where: robot.random.q0 draws starts off this place "
                                         "(omit 'where' to hold each start's placement)");
    }
    const Vector3 p = framePlacement(model, data, held.frame).p;
    double violation = 0.0;
    for (int r = 0; r < 3; ++r) {
      if (specs[k].axes[r]) violation = std::max(violation, std::abs(p[r] - (*specs[k].where)[r]));
    }
    if (violation > 1e-6) {
      problems.add(specs[k].whereAt, "constraints[" + std::to_string(k) +
                                         "].where: the start configuration (robot.q0) puts " +
                                         specs[k].frame + " " + formatNumber(violation) +
                                         " m off the constraint (omit 'where' to hold the start "
                                         "placement)");
    }
  }
  // Controllability at q0: the free task rows' accelerations J M_c⁻¹ P B τ, M_c⁻¹ P = (P M P)⁺
  // (37), P = I − J_c⁺ J_c (6), reach every direction of the task.
  const std::array<bool, 6> axes = freeTaskAxes(task, frame, constraints);
  Matrix6X J6 = Matrix6X::Zero(6, model.nv);
  computeFrameJacobian(model, data, q0, frame, J6);
  MatrixX J(std::count(axes.begin(), axes.end(), true), model.nv);
  for (int r = 0, i = 0; r < taskRows(task); ++r) {
    if (axes[r]) J.row(i++) = J6.row(axisOfRow(task, r));
  }
  if (J.rows() == 0) {
    problems.add(robotAt, "constraints: they hold every row of the task on " +
                              model.frames[frame].name + ": nothing is left to control");
    return;
  }
  MatrixX P = MatrixX::Identity(model.nv, model.nv);
  ConstraintSet set(model, constraints);
  if (set.rows() > 0) {
    computeJointJacobians(model, data, q0);
    set.compute(model, data);
    MatrixX JcPinv;
    PseudoInverse(set.rows()).compute(set.Jc, JcPinv);
    P -= JcPinv * set.Jc;
  }
  const MatrixX M = crba(model, data, q0);
  MatrixX McInvP;
  PseudoInverse(model.nv).computeSymmetric(P * M * P, McInvP);
  MatrixX B = MatrixX::Identity(model.nv, model.nv);
  for (int j : passiveJoints) B(j, j) = 0.0;
  const MatrixX A = J * McInvP * B;
  Eigen::JacobiSVD<MatrixX> svd(A);
  svd.setThreshold(1e-8);
  const auto rank = svd.rank();
  if (rank < J.rows()) {
    problems.add(passive.joints.empty() ? robotAt : passive.where,
                 std::string(passive.joints.empty()
                                 ? "constraints: with them"
                                 : "robot.passive: with joints [" + joinList(passive.joints) +
                                       "] passive and the constraints") +
                     ", the actuated joints reach only " + std::to_string(rank) + " of the " +
                     std::to_string(J.rows()) +
                     " task directions at robot.q0 (rank of J M_c⁻¹ P B, mistry (15-17))");
  }
}

}  // namespace cosmos
