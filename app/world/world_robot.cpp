// The robot, simulation, controller and fields sections of a world file (worlds/SCHEMA.md) read
// into their specs, every problem at its place; what needs the URDF is kept in Pending.
#include "app/world/world_parser.hpp"

namespace cosmos::world_detail {

void parseRobot(Parser& P, const WorldNode& node, RobotSpec& robot, Pending& pending) {
  MapReader r(node, "robot", P.problems());
  robot.where = node.where;
  if (const WorldNode* n = r.require("urdf")) {
    std::string relative;
    if (readString(*n, "robot.urdf", P.problems(), relative)) {
      robot.urdf = P.resolvePath(*n, relative);
      pending.urdf = n->where;
      pending.haveUrdf = true;
    }
  }
  if (const WorldNode* n = r.get("frame")) {
    readString(*n, "robot.frame", P.problems(), robot.frame);
    pending.frame = n->where;
  }
  if (const WorldNode* n = r.get("base")) {
    pending.base = n->where;
    if (n->isScalar()) {
      pending.baseMode = parseBaseMode(*n, "robot.base", P.problems());
    } else {
      MapReader b(*n, "robot.base", P.problems());
      if (const WorldNode* type = b.get("type")) {
        pending.baseMode = parseBaseMode(*type, "robot.base.type", P.problems());
      }
      robot.base = P.pose(b);
    }
  }
  pending.q0 = P.jointVector(r, "q0");
  pending.v0 = P.jointVector(r, "v0");
  double s = 0.0;
  if (P.number(r, "model_error", s, Bound::NonNegative)) {
    if (s >= 1.0) {
      P.problems().add(
          node.find("model_error")->where,
          "robot.model_error: must be in [0, 1) (a relative scale), got " + formatNumber(s));
    } else {
      robot.modelError = s;
    }
  }
  if (const WorldNode* n = r.get("control_model")) {
    std::string relative;
    if (readString(*n, "robot.control_model", P.problems(), relative)) {
      robot.controlModel = P.resolvePath(*n, relative);
      pending.controlModel = n->where;
    }
  }
  if (const WorldNode* n = r.get("payload")) {
    MapReader pr(*n, "robot.payload", P.problems());
    PayloadSpec payload;
    if (pr.require("mass") != nullptr)
      P.number(pr, "mass", payload.mass, Bound::NonNegative, "[kg]");
    P.vector3(pr, "com", payload.com);
    P.boolean(pr, "known", payload.known);
    robot.payload = payload;
  }
  pending.armature = P.drivesVector(r, "armature", &JointDrives::armature);
  pending.robotFriction = P.drivesVector(r, "friction", &JointDrives::viscousFriction);
  if (const WorldNode* n = r.get("random")) {
    MapReader rr(*n, "robot.random", P.problems());
    pending.q0Range = P.jointVector(rr, "q0", Bound::NonNegative);
  }
  if (const WorldNode* n = r.get("passive")) robot.passive = parsePassive(*n, P.problems());
}

void parseSimulation(Parser& P, const WorldNode& node, SimulationSpec& sim, Pending& pending) {
  MapReader r(node, "simulation", P.problems());
  pending.friction = P.jointVector(r, "friction", Bound::NonNegative, true);
  P.number(r, "dt", sim.dt, Bound::Positive, "[s]");
  if (r.require("duration") != nullptr &&
      P.number(r, "duration", sim.duration, Bound::Positive, "[s]") &&
      sim.duration / sim.dt > kMaxSteps) {
    P.problems().add(node.find("duration")->where,
                     "simulation.duration: " + formatNumber(sim.duration) +
                         " s at dt = " + formatNumber(sim.dt) + " s is " +
                         formatNumber(sim.duration / sim.dt) + " steps, more than the " +
                         formatNumber(kMaxSteps) + " a run may take (shorten it or raise dt)");
  }
  std::string integrator;
  if (P.string(r, "integrator", integrator)) {
    if (integrator == "semi_implicit_euler" || integrator == "euler") {
      sim.integrator = Integrator::SemiImplicitEuler;
    } else if (integrator == "rk4") {
      sim.integrator = Integrator::RungeKutta4;
    } else {
      const std::string guess = closestMatch(integrator, {"semi_implicit_euler", "euler", "rk4"});
      P.problems().add(node.find("integrator")->where,
                       "simulation.integrator: unknown integrator '" + integrator + "'" +
                           (guess.empty() ? " (known: semi_implicit_euler, rk4)"
                                          : " (did you mean '" + guess + "'?)"));
    }
  }
  if (const WorldNode* n = r.get("rates")) {
    if (n->isScalar()) {
      if (n->scalar == "cosmos1987") {
        sim.rates = RateOptions::cosmos1987();
      } else {
        P.problems().add(n->where,
                         "simulation.rates: expected cosmos1987 or {servo: Hz, "
                         "coefficients: Hz}, got " +
                             n->describe());
      }
    } else {
      MapReader rates(*n, "simulation.rates", P.problems());
      P.number(rates, "servo", sim.rates.servoRate, Bound::NonNegative, "[Hz]");
      P.number(rates, "coefficients", sim.rates.coefficientRate, Bound::NonNegative, "[Hz]");
    }
    const double physics = 1.0 / sim.dt;
    for (const double rate : {sim.rates.servoRate, sim.rates.coefficientRate}) {
      if (rate > physics * (1.0 + 1e-9)) {
        P.problems().add(n->where, "simulation.rates: " + formatNumber(rate) +
                                       " Hz is faster than the physics step (1/dt = " +
                                       formatNumber(physics) + " Hz)");
      }
    }
  }
  std::string proximity;
  if (const WorldNode* n = r.get("proximity");
      n != nullptr && readString(*n, "simulation.proximity", P.problems(), proximity)) {
    if (proximity == "servo" || proximity == "coefficients") {
      sim.proximityWithCoefficients = proximity == "coefficients";
    } else {
      P.problems().add(n->where, "simulation.proximity: expected servo or coefficients, got '" +
                                     proximity + "'");
    }
  }
  P.vector3(r, "gravity", sim.gravity);
  if (const WorldNode* n = r.get("seed")) {
    long seed = 0;
    if (readInteger(*n, "simulation.seed", P.problems(), seed)) {
      if (seed < 0) {
        P.problems().add(n->where, "simulation.seed: must be ≥ 0");
      } else {
        sim.seed = static_cast<std::uint64_t>(seed);
      }
    }
  }
  P.boolean(r, "limit_effort", sim.limitEffort);
  if (const WorldNode* n = r.get("noise")) {
    MapReader noise(*n, "simulation.noise", P.problems());
    P.number(noise, "q", sim.noiseQ, Bound::NonNegative, "[rad]");
    P.number(noise, "v", sim.noiseV, Bound::NonNegative, "[rad/s]");
  }
  P.number(r, "actuator_bandwidth", sim.actuatorBandwidth, Bound::NonNegative, "[Hz]");
  P.number(r, "torque_noise", sim.torqueNoise, Bound::NonNegative, "[N·m]");
  P.number(r, "delay", sim.delay, Bound::NonNegative, "[s]");
  if (const WorldNode* n = r.get("pushes")) {
    if (!n->isSequence()) {
      P.problems().add(n->where,
                       "simulation.pushes: expected a list of pushes, got " + n->describe());
    } else {
      for (std::size_t k = 0; k < n->items.size(); ++k) {
        const std::string name = "simulation.pushes[" + std::to_string(k) + "]";
        MapReader pr(n->items[k], name, P.problems());
        PushSpec push;
        pending.pushLinks.push_back(n->items[k].where);
        if (const WorldNode* link = pr.require("link")) {
          readString(*link, pr.path("link"), P.problems(), push.link);
          pending.pushLinks.back() = link->where;
        }
        P.vector3(pr, "point", push.point);
        if (pr.require("force") != nullptr) P.vector3(pr, "force", push.force);
        P.number(pr, "start", push.start, Bound::NonNegative, "[s]");
        if (pr.require("end") != nullptr) P.number(pr, "end", push.end, Bound::NonNegative, "[s]");
        if (push.end < push.start) {
          P.problems().add(n->items[k].where, name + ": end " + formatNumber(push.end) +
                                                  " s is before start " + formatNumber(push.start) +
                                                  " s");
        }
        sim.pushes.push_back(push);
      }
    }
  }
  if (const WorldNode* n = r.get("stall")) {
    MapReader st(*n, "simulation.stall", P.problems());
    P.number(st, "speed", sim.stallSpeed, Bound::NonNegative, "[m/s]");
    P.number(st, "time", sim.stallTime, Bound::Positive, "[s]");
    P.number(st, "progress", sim.stallProgress, Bound::Positive, "[m]");
  }
  P.boolean(r, "stop_at_goal", sim.stopAtGoal);
  P.number(r, "record_every", sim.recordEvery, Bound::NonNegative, "[s]");
}

namespace {

std::optional<Vector3> gain(Parser& P, MapReader& r, const std::string& key) {
  const WorldNode* n = r.get(key);
  if (n == nullptr) return std::nullopt;
  Vector3 g;
  if (n->isScalar()) {
    double s = 0.0;
    if (!readNumber(*n, r.path(key), P.problems(), s)) return std::nullopt;
    g = Vector3::Constant(s);
  } else {
    std::vector<double> v;
    if (!readNumbers(*n, r.path(key), P.problems(), v, 3)) return std::nullopt;
    g = Vector3(v[0], v[1], v[2]);
  }
  if ((g.array() < 0.0).any()) {
    P.problems().add(n->where, r.path(key) + ": gains must be ≥ 0");
    return std::nullopt;
  }
  return g;
}

}  // namespace

void parseController(Parser& P, const WorldNode& node, ControllerSpec& c, Pending& pending) {
  MapReader r(node, "controller", P.problems());
  if (const WorldNode* n = r.get("law")) {
    readString(*n, "controller.law", P.problems(), c.law);
    pending.law = n->where;
  }
  std::string task;
  if (const WorldNode* n = r.get("task");
      n != nullptr && readString(*n, "controller.task", P.problems(), task)) {
    pending.task = n->where;
    if (task == "position") {
      c.task = TaskType::Position;
    } else if (task == "pose") {
      c.task = TaskType::Pose;
    } else {
      P.problems().add(n->where, "controller.task: expected position or pose, got '" + task + "'");
    }
  }
  if (const WorldNode* n = r.get("gains")) {
    MapReader g(*n, "controller.gains", P.problems());
    c.kp = gain(P, g, "kp");
    c.kd = gain(P, g, "kd");
    c.ko = gain(P, g, "ko");
    c.ka = gain(P, g, "ka");
  }
  P.number(r, "xi", c.xi, Bound::NonNegative, "[1/s]");
  bool nullSpaceGravity = false;
  if (P.boolean(r, "null_space_gravity", nullSpaceGravity)) c.nullSpaceGravity = nullSpaceGravity;
  if (const WorldNode* n = r.get("posture")) {
    MapReader pr(*n, "controller.posture", P.problems());
    pending.posture = P.jointVector(pr, "q");
    P.number(pr, "omega", c.postureOmega, Bound::Positive, "[rad/s]");
    pending.postureWeight = P.jointVector(pr, "weight", Bound::NonNegative, true);
    P.number(pr, "gain", c.postureGain, Bound::NonNegative);
    pending.jointDamping = P.jointVector(pr, "damping", Bound::NonNegative, true);
    pending.jointStiffness = P.jointVector(pr, "stiffness", Bound::NonNegative, true);
  }
}

void parseBarrier(Parser& P, MapReader& r, BarrierSpec& b, const std::string& etaUnit,
                  const std::string& rhoUnit, const std::string& capUnit) {
  P.optionalNumber(r, "eta", b.eta, Bound::NonNegative, etaUnit);
  P.optionalNumber(r, "rho0", b.rho0, Bound::Positive, rhoUnit);
  P.optionalNumber(r, "force_cap", b.forceCap, Bound::Positive, capUnit);
}

void parseFields(Parser& P, const WorldNode& node, FieldSpec& f, Pending& pending) {
  MapReader r(node, "fields", P.problems());
  parseBarrier(P, r, f.obstacle, "[N·m³]", "[m]", "[N]");
  std::string mapping;
  if (const WorldNode* n = r.get("mapping");
      n != nullptr && readString(*n, "fields.mapping", P.problems(), mapping)) {
    if (mapping == "jacobian" || mapping == "decoupled") {
      f.decoupled = mapping == "decoupled";
    } else {
      P.problems().add(n->where,
                       "fields.mapping: expected jacobian or decoupled, got '" + mapping + "'");
    }
  }
  P.optionalNumber(r, "decoupled_force_max", f.decoupledForceMax, Bound::Positive, "[N]");
  P.optionalNumber(r, "damping", f.damping, Bound::NonNegative, "[N·s/m]");
  P.optionalNumber(r, "stiffness_bound", f.stiffnessBound, Bound::NonNegative);
  P.number(r, "v_max", f.vMax, Bound::Positive, "[m/s]");
  P.optionalNumber(r, "w_max", f.wMax, Bound::Positive, "[rad/s]");
  if (const WorldNode* n = r.get("joint_limits")) {
    if (n->isScalar()) {
      bool on = true;
      if (readBool(*n, "fields.joint_limits", P.problems(), on)) f.jointLimits = on;
    } else {
      MapReader j(*n, "fields.joint_limits", P.problems());
      bool on = true;
      parseBarrier(P, j, f.jointLimit, "[N·m·rad²]", "[rad]", "[N·m]");
      f.jointLimits = P.boolean(j, "enabled", on) ? on : true;
    }
  }
  if (const WorldNode* n = r.get("self_collision")) {
    if (n->isScalar()) {
      bool on = true;
      if (readBool(*n, "fields.self_collision", P.problems(), on)) f.selfCollision = on;
    } else {
      MapReader s(*n, "fields.self_collision", P.problems());
      // `enabled`, else on when a barrier key is given; disabled_pairs alone changes nothing
      // else (they also apply to contact detection).
      bool on = true;
      parseBarrier(P, s, f.self, "[N·m³]", "[m]", "[N]");
      if (P.boolean(s, "enabled", on)) {
        f.selfCollision = on;
      } else if (f.self.eta || f.self.rho0 || f.self.forceCap) {
        f.selfCollision = true;
      }
      if (const WorldNode* pairs = s.get("disabled_pairs")) {
        if (!pairs->isSequence()) {
          P.problems().add(pairs->where,
                           "fields.self_collision.disabled_pairs: expected a list "
                           "of [link, link] pairs, got " +
                               pairs->describe());
        } else {
          for (const WorldNode& pair : pairs->items) {
            if (!pair.isSequence() || pair.items.size() != 2 || !pair.items[0].isScalar() ||
                !pair.items[1].isScalar()) {
              P.problems().add(pair.where,
                               "fields.self_collision.disabled_pairs: expected "
                               "[link, link], got " +
                                   pair.describe());
              continue;
            }
            f.disabledPairs.emplace_back(pair.items[0].scalar, pair.items[1].scalar);
            pending.disabledPairs.push_back(pair.where);
          }
        }
      }
    }
  }
}

}  // namespace cosmos::world_detail
