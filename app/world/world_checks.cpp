// The checks of a world that need its robot model: joint vectors sized against the URDF, limits,
// goals within reach (damped-least-squares IK), the control model's kinematics, and the start
// configuration free of collision.
#include "app/world/world_parser.hpp"

namespace cosmos::world_detail {

namespace {

// A task-space goal that no configuration within the joint limits reaches — closer than the sum of
// the link lengths, yet out of reach of this arm's joints — is a problem that says by how much it
// misses: damped-least-squares IK (planner/ik.hpp) from q0 and 31 random starts, the goal counted
// reachable when the closest attempt ends within its tolerance and random range.
void checkGoalByIk(const Model& model, int frame, const WorldSpec& w, std::size_t k,
                   Problems& problems) {
  const GoalSpec& g = w.goals[k];
  IkOptions options;
  options.orientation = w.controller.task == TaskType::Pose && g.orientation.has_value();
  options.attempts = 32;
  options.maxIterations = 300;
  const SE3 target{g.orientation ? g.orientation->toRotationMatrix() : Matrix3::Identity(),
                   g.position};
  const IkReach r = ikReach(model, frame, target, w.robot.q0, options);
  if (r.converged) return;
  const std::string goal = "goals[" + std::to_string(k) + "]: ";
  const double slack = g.tolerance + g.positionRange.norm();
  if (r.positionError > slack) {
    problems.add(g.where, goal + "no configuration within the joint limits puts " + w.robot.frame +
                              " at " + formatVector(g.position) + ": the closest misses it by " +
                              formatNumber(r.positionError) + " m (IK from 32 starts; tolerance " +
                              formatNumber(slack) + " m)");
  } else if (options.orientation && r.orientationError > g.orientationTolerance) {
    problems.add(g.where, goal + w.robot.frame + " reaches " + formatVector(g.position) +
                              " but not the orientation: the closest is " +
                              formatNumber(r.orientationError) + " rad off (IK from 32 starts)");
  }
}

}  // namespace

void checkWithModel(Parser& P, WorldSpec& w, const Pending& pending, const Model& model) {
  Problems& problems = P.problems();
  // Operational frame.
  int frame = static_cast<int>(model.frames.size()) - 1;
  if (!w.robot.frame.empty()) {
    frame = model.frameIndex(w.robot.frame);
    if (frame < 0) {
      std::vector<std::string> names;
      for (const Frame& f : model.frames) names.push_back(f.name);
      const std::string guess = closestMatch(w.robot.frame, names);
      problems.add(pending.frame, "robot.frame: the URDF has no frame '" + w.robot.frame + "'" +
                                      (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
    }
  } else if (frame >= 0) {
    w.robot.frame = model.frames[frame].name;
  }
  // Joint vectors.
  w.robot.q0 = P.resolve(pending.q0, model.nq, "one per configuration coordinate");
  if (!pending.q0.given) w.robot.q0 = model.neutralConfiguration();
  if (w.robot.q0.size() == model.nq) {
    for (int k = 0; k < model.nq; ++k) {
      const double lo = model.lowerPosition[k], hi = model.upperPosition[k], x = w.robot.q0[k];
      if (x < lo - 1e-9 || x > hi + 1e-9) {
        int body = 1;
        while (body + 1 < model.nbodies && model.idxQ[body + 1] <= k) ++body;
        // Not given: the neutral configuration, reported at the robot section.
        problems.add(pending.q0.given ? pending.q0.where : w.robot.where,
                     std::string(pending.q0.given ? "" : "robot.q0 not given: the default ") +
                         "robot.q0[" + std::to_string(k) + "]: " + formatNumber(x) +
                         " is outside the limits [" + formatNumber(lo) + ", " + formatNumber(hi) +
                         "] of " + model.jointName[body] + " (angles are in radians)");
      }
    }
  }
  w.robot.v0 = P.resolve(pending.v0, model.nv, "one per joint velocity");
  if (!pending.v0.given) w.robot.v0 = VectorX::Zero(model.nv);
  w.robot.q0Range = P.resolve(pending.q0Range, model.nq, "one per configuration coordinate");
  if (!pending.q0Range.given) w.robot.q0Range = VectorX::Zero(model.nq);
  w.robot.qLower = model.lowerPosition;
  w.robot.qUpper = model.upperPosition;
  w.robot.armature = P.resolve(pending.armature, model.nv, "one per joint");
  w.simulation.friction = P.resolve(pending.friction, model.nv, "one per joint");
  if (pending.robotFriction.given && pending.friction.given) {
    problems.add(pending.robotFriction.where,
                 "robot.friction: simulation.friction is given too (at line " +
                     std::to_string(pending.friction.where.line) + "): give one");
  } else if (pending.robotFriction.given) {
    w.simulation.friction = P.resolve(pending.robotFriction, model.nv, "one per joint");
  }
  w.controller.posture = P.resolve(pending.posture, model.nv, "one per joint");
  w.controller.postureWeight = P.resolve(pending.postureWeight, model.nv, "one per joint");
  w.controller.jointDamping = P.resolve(pending.jointDamping, model.nv, "one per joint");
  w.controller.jointStiffness = P.resolve(pending.jointStiffness, model.nv, "one per joint");
  // Pushes: the link must exist and move.
  for (std::size_t k = 0; k < w.simulation.pushes.size(); ++k) {
    const PushSpec& push = w.simulation.pushes[k];
    if (push.link.empty()) continue;
    const int f = model.frameIndex(push.link);
    if (f < 0 || model.frames[f].body == 0) {
      std::vector<std::string> names;
      for (const Frame& fr : model.frames) names.push_back(fr.name);
      const std::string guess = closestMatch(push.link, names);
      problems.add(pending.pushLinks[k],
                   "simulation.pushes[" + std::to_string(k) + "].link: " +
                       (f < 0 ? "no link '" + push.link + "' in the URDF"
                              : "'" + push.link + "' does not move (it is fixed to the base)") +
                       (f < 0 && !guess.empty() ? " (did you mean '" + guess + "'?)" : ""));
    }
  }
  for (const SensorSpec& sensor : w.sensors) {
    if (!sensor.frame.empty() && model.frameIndex(sensor.frame) < 0) {
      problems.add(sensor.where, "sensors: the URDF has no frame '" + sensor.frame + "'");
    }
  }
  for (std::size_t k = 0; k < w.fields.disabledPairs.size(); ++k) {
    for (const std::string& link :
         {w.fields.disabledPairs[k].first, w.fields.disabledPairs[k].second}) {
      if (model.frameIndex(link) < 0) {
        problems.add(pending.disabledPairs[k],
                     "fields.self_collision.disabled_pairs: no link '" + link + "' in the URDF");
      }
    }
  }
  // Joint-space goals: sizes and limits, then the frame's pose there.
  for (std::size_t k = 0; k < w.goals.size(); ++k) {
    GoalSpec& g = w.goals[k];
    const JointVector& joints = pending.goalJoints[k];
    if (!joints.given) continue;
    g.joints = P.resolve(joints, model.nq, "one per configuration coordinate");
    if (g.joints.size() != model.nq) continue;
    for (int i = 0; i < model.nq; ++i) {
      const double lo = model.lowerPosition[i], hi = model.upperPosition[i], x = g.joints[i];
      if (x < lo - 1e-9 || x > hi + 1e-9) {
        problems.add(joints.where, "goals[" + std::to_string(k) + "].joints[" + std::to_string(i) +
                                       "]: " + formatNumber(x) + " is outside the limits [" +
                                       formatNumber(lo) + ", " + formatNumber(hi) + "]");
      }
    }
    if (frame < 0) continue;
    Data data(model);
    forwardKinematics(model, data, g.joints);
    const SE3 pose = framePlacement(model, data, frame);
    g.position = pose.p;
    g.orientation = Eigen::Quaterniond(pose.R);
  }
  // Reach of every goal.
  if (frame >= 0) {
    const auto [origin, reach] = reachBound(model, frame);
    for (std::size_t k = 0; k < w.goals.size(); ++k) {
      const GoalSpec& g = w.goals[k];
      if (!g.attach.empty() && g.attachObstacle < 0) continue;  // no obstacle: no pose to check
      const double d = (g.position - origin).norm();
      if (d - g.positionRange.norm() > reach) {
        problems.add(g.where, "goals[" + std::to_string(k) + "]: " + formatVector(g.position) +
                                  " is " + formatNumber(d) + " m from the first joint at " +
                                  formatVector(origin) + ", beyond the reach of " + w.robot.frame +
                                  " (" + formatNumber(reach) + " m, the sum of the link lengths)");
      } else if (g.joints.size() == 0 && std::isfinite(reach) && w.robot.q0.size() == model.nq) {
        checkGoalByIk(model, frame, w, k, problems);
      }
    }
  }
  if (!w.constraints.empty() || !w.robot.passive.joints.empty()) {
    checkConstraints(model, frame, w.controller.task, w.robot.q0, w.robot.q0Range, w.constraints,
                     w.robot.passive, w.robot.where, problems);
  }
}

/// robot.control_model must load and have robot.urdf's kinematics: it may differ in its inertias
/// only (an identified model, app/commands/identify_command.hpp).
void checkControlModel(Problems& problems, const WorldSpec& w, const Pending& pending,
                       const Model& plant) {
  try {
    Model control = loadUrdf(w.robot.controlModel);
    placeRobotBase(control, w.robot.base);
    if (!sameKinematics(plant, control)) {
      problems.add(pending.controlModel, "robot.control_model: " + w.robot.controlModel +
                                             " has other joints than robot.urdf (it may differ "
                                             "in its inertias only)");
    }
  } catch (const LoadError& e) {
    problems.add(pending.controlModel, std::string("robot.control_model: ") + e.what());
  }
}

/// The start configuration (robot.q0, the base placed) against the obstacles whose shape and
/// motion were read without a problem (`valid`) and the self pairs the episode checks: a pair
/// inside another there is a problem, the deepest one per obstacle (at the obstacle) and per pair
/// of links (at robot.q0). The pairs no configuration changes (CollisionModel::invariantPair: a
/// base standing in the floor) are not: no motion could avoid them, and the run leaves them out.
/// `links` holds the robot's geometry only; an OctoMap obstacle is skipped beside mesh links
/// (already a problem).
void checkStart(Problems& problems, const WorldSpec& w, const std::vector<bool>& valid,
                const Pending& pending, const Model& model, CollisionModel links, bool meshLinks) {
  if (w.robot.q0.size() != model.nq || !w.robot.q0.allFinite()) return;
  std::vector<const ObstacleSpec*> specOf;
  for (std::size_t k = 0; k < w.obstacles.size(); ++k) {
    const ObstacleSpec& o = w.obstacles[k];
    if (!valid[k] || (o.kind == ObstacleKind::OccupancyMap && meshLinks)) continue;
    links.addObstacle(o.name, o.shape, o.pose, o.motion);
    specOf.push_back(&o);
  }
  CollisionData cdata(links);
  Data data(model);
  forwardKinematics(model, data, w.robot.q0);
  computeProximity(links, cdata, data, 0.0);  // ρ0 = 0: the pairs with a negative distance
  std::vector<const Proximity*> deepest(specOf.size(), nullptr);
  std::map<std::pair<std::string, std::string>, double> selfDepth;
  for (int k = 0; k < cdata.count; ++k) {
    const Proximity& p = cdata.proximities[static_cast<std::size_t>(k)];
    const std::string& link = links.geometries[static_cast<std::size_t>(p.geometry)].link;
    if (p.obstacle >= 0) {
      const Proximity*& d = deepest[static_cast<std::size_t>(p.obstacle)];
      if (d == nullptr || p.distance < d->distance) d = &p;
    } else {
      const std::string& other = links.geometries[static_cast<std::size_t>(p.otherGeometry)].link;
      double& depth = selfDepth[std::minmax(link, other)];
      depth = std::max(depth, -p.distance);
    }
  }
  for (std::size_t o = 0; o < specOf.size(); ++o) {
    if (deepest[o] == nullptr) continue;
    const std::string& link = links.geometries[static_cast<std::size_t>(deepest[o]->geometry)].link;
    problems.add(specOf[o]->where, "obstacles." + specOf[o]->name +
                                       ": the start configuration puts link '" + link + "' " +
                                       formatNumber(-deepest[o]->distance) +
                                       " m inside this obstacle (robot.q0)");
  }
  for (const auto& [pair, depth] : selfDepth) {
    problems.add(pending.q0.given ? pending.q0.where : w.robot.where,
                 "robot.q0: the start configuration puts links '" + pair.first + "' and '" +
                     pair.second + "' " + formatNumber(depth) + " m inside each other");
  }
}

namespace {

/// Half the thinnest extent of a solid obstacle's shape [m]: a link driven deeper than this may
/// reach the closest point of its other side, whose normal pushes it on through. +∞ for shapes
/// without one (half-spaces) and for meshes and maps (not checked).
double halfThickness(const Shape& shape) {
  const double r = shape.size.x(), length = shape.size.z();
  switch (shape.type) {
    case ShapeType::Sphere:
    case ShapeType::Capsule:
      return r;
    case ShapeType::Box:
      return shape.size.minCoeff();
    case ShapeType::Cylinder:
      return std::min(r, 0.5 * length);
    case ShapeType::Cone:  // its inscribed sphere
      return r * length / (r + std::hypot(r, length));
    default:
      return std::numeric_limits<double>::infinity();
  }
}

}  // namespace

/// A warning for each solid obstacle thinner than twice the depth a link can reach in it at the
/// hand's speed limit v = fields.v_max: the Hunt-Crossley spring of stiffness k stops a moving
/// mass m at speed v within δ_s = (5 m v² / (4 k))^(2/5) (½ m v² = ⅖ k δ_s^(5/2), damping and the
/// drive's push left out), with m the robot's whole moving mass (no point faster than v: the
/// kinetic energy is at most ½ m v²); and a step of dt travels v dt, of which what exceeds the
/// contact range kContactRange may pass before the contact is seen. Past half the thickness h
/// the link may come out on the far side: warned when δ_s + max(0, v dt − kContactRange) ≥ h.
void checkSolidThickness(WorldSpec& w, const Model& model) {
  double m = w.robot.payload ? w.robot.payload->mass : 0.0;
  for (int i = 1; i < model.nbodies; ++i) m += model.inertia[static_cast<std::size_t>(i)].m;
  const double v = w.fields.vMax, dt = w.simulation.dt;
  const double lag = std::max(0.0, v * dt - kContactRange);
  const auto mm = [](double x) { return formatNumber(std::round(x * 1e4) / 10.0) + " mm"; };
  for (const ObstacleSpec& o : w.obstacles) {
    const double h = halfThickness(o.shape), k = o.contact.stiffness;
    if (!o.solid || !std::isfinite(h) || !(m > 0.0) || !(k > 0.0)) continue;
    const double stop = std::pow(5.0 * m * v * v / (4.0 * k), 0.4);
    if (stop + lag < h) continue;
    // The speed at which the link stops within h without passing the contact range in a step.
    const double safe =
        std::min(std::sqrt(4.0 * k * std::pow(h, 2.5) / (5.0 * m)), kContactRange / dt);
    w.warnings.push_back(
        {o.where,
         "warning: obstacles." + o.name + ": a link at fields.v_max = " + formatNumber(v) +
             " m/s may sink " + mm(stop + lag) + " into this solid obstacle, more than half its " +
             "thickness (" + mm(h) + "), and pass through it: the contact stops the robot's " +
             formatNumber(std::round(m * 100.0) / 100.0) + " kg within (5 m v² / (4 k))^(2/5) = " +
             mm(stop) + " at k = " + formatNumber(k) + " N/m^1.5" +
             (lag > 0.0 ? " after " + mm(lag) + " of one step's travel beyond the " +
                              mm(kContactRange) + " contact range"
                        : "") +
             " (make it at least " + mm(std::ceil(2e4 * (stop + lag)) / 1e4) +
             " thick, stiffer, or fields.v_max ≤ " +
             formatNumber(std::floor(safe * 100.0) / 100.0) + " m/s)"});
  }
}

}  // namespace cosmos::world_detail
