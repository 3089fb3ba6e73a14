#include "app/episode.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <span>
#include <sstream>

#include "app/format.hpp"
#include "app/posture_gains.hpp"
#include "app/world_constraints.hpp"
#include "core/controller_factory.hpp"
#include "core/controller_khatib.hpp"
#include "core/controller_multi_point.hpp"
#include "core/crba.hpp"
#include "core/error.hpp"
#include "core/floating_base.hpp"
#include "core/kinematics.hpp"
#include "core/model_error.hpp"
#include "core/urdf.hpp"
#include "fields/servo_step.hpp"
#include "planner/goal_sequencer.hpp"
#include "planner/ik.hpp"

namespace cosmos {

const char* eventTypeName(EventType type) {
  switch (type) {
    case EventType::GoalReached:
      return "goal_reached";
    case EventType::Collision:
      return "collision";
    case EventType::Saturation:
      return "saturation";
    case EventType::Stall:
      return "stall";
    case EventType::NonFinite:
      return "non_finite";
    case EventType::Plan:
      return "plan";
    case EventType::Replan:
      return "replan";
    case EventType::PlanFailed:
      return "plan_failed";
  }
  return "?";
}

namespace {

constexpr std::size_t kEventCapacity = 4096;
constexpr std::size_t kPairsPerSample = 8;
// A run file holds at most 10^7 samples (several GB in memory); the first 2^16 are reserved.
constexpr double kMaxRecordedSamples = 1e7;
constexpr std::size_t kReservedSamples = std::size_t{1} << 16;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSelfContactRange = 1e-3;  // [m], self pairs without the self field
// [m] Range of the contact query of solid obstacles: pairs this close are the plant's contact
// candidates for the next step, whose depth it evaluates at every stage; 5 steps of travel at
// 1 m/s and the default dt, so a contact that begins within a step is not missed.
constexpr double kContactRange = 5e-3;

// One seed for each random stream of an episode, from the episode seed ("nois", "merr"), so
// that the streams are independent of each other and of the world randomisation ("worl").
std::seed_seq::result_type streamTag(const char (&tag)[5]) {
  return static_cast<std::uint32_t>(tag[0]) << 24 | static_cast<std::uint32_t>(tag[1]) << 16 |
         static_cast<std::uint32_t>(tag[2]) << 8 | static_cast<std::uint32_t>(tag[3]);
}

std::uint64_t streamSeed(std::uint64_t seed, const char (&tag)[5]) {
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                         streamTag(tag)};
  std::mt19937_64 rng(sequence);
  return rng();
}

// The robot of the world (or, given `urdf`, the robot of another URDF placed the same way) with its
// rotors (robot.armature); with its payload (robot.payload) unless withPayload is false: a point
// mass at the payload's centre of mass added to the operational frame's body.
Model buildModel(const WorldSpec& w, bool withPayload = true, const std::string& urdf = {}) {
  Model model = loadUrdf(urdf.empty() ? w.robot.urdf : urdf);
  placeRobotBase(model, w.robot.base);
  model.gravity = w.simulation.gravity;
  if (w.robot.armature.size() > 0) model.armature = w.robot.armature;
  if (withPayload && w.robot.payload) {
    const int f = model.frameIndex(w.robot.frame);
    if (f < 0) throw LoadError(w.robot.urdf, 0, "robot.frame", "no frame '" + w.robot.frame + "'");
    const Frame& frame = model.frames[static_cast<std::size_t>(f)];
    model.appendInertia(frame.body,
                        Inertia::fromMassComInertia(w.robot.payload->mass,
                                                    frame.placement.actPoint(w.robot.payload->com),
                                                    Matrix3::Zero()));
  }
  return model;
}

// The controller's model: the plant's, or robot.control_model's URDF, without a payload it does
// not know of, perturbed by robot.model_error.
Model buildControlModel(const WorldSpec& w, const Model& plantModel) {
  const bool unknownPayload = w.robot.payload && !w.robot.payload->known;
  const Model model = !w.robot.controlModel.empty()
                          ? buildModel(w, !unknownPayload, w.robot.controlModel)
                          : (unknownPayload ? buildModel(w, false) : plantModel);
  if (w.robot.modelError <= 0.0) return model;
  const std::uint64_t s = streamSeed(w.simulation.seed, "merr");
  std::seed_seq sequence{static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(s >> 32)};
  std::mt19937 rng(sequence);
  return perturbModel(model, {w.robot.modelError}, rng);
}

PlantOptions plantOptions(const WorldSpec& w, const Model& model) {
  PlantOptions o;
  o.dt = w.simulation.dt;
  o.integrator = w.simulation.integrator;
  o.viscousFriction = w.simulation.friction;
  o.limitEffort = w.simulation.limitEffort;
  o.noiseQ = w.simulation.noiseQ;
  o.noiseV = w.simulation.noiseV;
  o.actuatorBandwidth = w.simulation.actuatorBandwidth;
  o.torqueNoise = w.simulation.torqueNoise;
  o.delaySteps = static_cast<int>(std::lround(w.simulation.delay / w.simulation.dt));
  o.seed = streamSeed(w.simulation.seed, "nois");
  for (const PushSpec& p : w.simulation.pushes) {
    const int f = model.frameIndex(p.link);
    if (f < 0) throw LoadError(w.file, 0, "simulation.pushes", "no link '" + p.link + "'");
    Push push;
    push.body = model.frames[f].body;
    push.point = model.frames[f].placement.actPoint(p.point);
    push.force = p.force;
    push.start = p.start;
    push.end = p.end;
    o.pushes.push_back(push);
  }
  o.constraints = makeConstraints(model, w.constraints, w.robot.q0);
  o.passiveJoints = passiveIndices(model, w.robot.passive.joints);
  // A free-floating base has no actuator (abiko §II): its 6 DOF (velocity indices 0-5) are
  // passive too.
  if (w.robot.baseMode == BaseMode::FreeFloating)
    o.passiveJoints.insert(o.passiveJoints.begin(), {0, 1, 2, 3, 4, 5});
  return o;
}

bool constrainedWorld(const WorldSpec& w) {
  return !w.constraints.empty() || !w.robot.passive.joints.empty();
}

std::string lawOf(const WorldSpec& w, const EpisodeOptions& options) {
  if (!w.tasks.empty()) {
    if (!options.controller.empty()) {
      throw LoadError(
          w.file, 0, "--controller",
          "the world's `tasks:` run the multi-point controller, not '" + options.controller + "'",
          "drop --controller, or the tasks");
    }
    return "multi_point";
  }
  const std::string law = options.controller.empty() ? w.controller.law : options.controller;
  const auto& names = controllerNames();
  if (std::find(names.begin(), names.end(), law) == names.end()) {
    throw LoadError("", 0, "--controller", "unknown controller '" + law + "'",
                    "known: " + joinList(names));
  }
  if (law == "computed_torque" || law == "pd_gravity") {
    throw LoadError("", 0, "--controller",
                    "'" + law + "' is a joint-space baseline; worlds give task-space goals",
                    "use khatib or one of the nakanishi laws");
  }
  if (constrainedWorld(w)) {
    const std::string constrained = constrainedLawFor(law);
    if (constrained.empty()) {
      throw LoadError("", 0, "--controller",
                      "'" + law + "' does not know the world's constraints or passive joints",
                      "use fa, far, uan, uacf or uapn (khatib and gauss run as fa)");
    }
    return constrained;
  }
  return law;
}

int frameOf(const WorldSpec& w, const Model& model) {
  const int f = model.frameIndex(w.robot.frame);
  if (f < 0) throw LoadError(w.robot.urdf, 0, "robot.frame", "no frame '" + w.robot.frame + "'");
  return f;
}

// Gains and posture of worlds/SCHEMA.md "controller": the law family's task gains, and posture
// gains critically damped at posture.omega on the diagonal of M at the rest posture
// (app/posture_gains.hpp) unless the world gives them.
ControllerConfig controllerConfig(const WorldSpec& w, const Model& model, const std::string& law,
                                  int frame, double servoPeriod) {
  const ControllerSpec& c = w.controller;
  ControllerConfig config;
  config.frame = frame;
  config.task = c.task;
  if (law.rfind("vel_", 0) == 0)
    config.gains = nakanishiGains(GainSetting::High, GainLaw::Velocity);
  if (c.kp) config.gains.Kp = *c.kp;
  if (c.kd) config.gains.Kd = *c.kd;
  if (c.ko) config.gains.Ko = *c.ko;
  if (c.ka) config.gains.Ka = *c.ka;
  config.qRest = c.posture.size() > 0 ? c.posture : w.robot.q0;
  Data data(model);
  setPostureGains(law, crba(model, data, config.qRest).diagonal(), c.postureOmega, config);
  if (c.postureWeight.size() > 0) config.Kw = c.postureWeight;
  if (c.jointDamping.size() > 0) config.Kqd = c.jointDamping;
  if (c.jointStiffness.size() > 0) config.Kqp = c.jointStiffness;
  config.alpha = c.postureGain;
  config.servoPeriod = servoPeriod;
  config.velocityProducts = w.simulation.rates.holdsCoefficients();
  if (constrainedWorld(w)) {
    ConstrainedControl& cc = config.constrained;
    cc.constraints = makeConstraints(model, w.constraints, w.robot.q0);
    cc.passiveJoints = passiveIndices(model, w.robot.passive.joints);
    cc.taskAxes = freeTaskAxes(c.task, frame, cc.constraints);
  }
  return config;
}

CollisionModel buildCollision(const WorldSpec& w, const Model& model) {
  CollisionOptions options;
  options.disabledLinkPairs = w.fields.disabledPairs;
  CollisionModel cmodel = loadCollisionModel(model, w.robot.urdf, options);
  for (const ObstacleSpec& o : w.obstacles) {
    cmodel.addObstacle(o.name, o.shape, o.pose, o.motion);
  }
  return cmodel;
}

// The plant's contact world (worlds/SCHEMA.md "Contact and force control"): the link geometry on
// the plant's model and the solid obstacles, without self pairs; empty without solid obstacles.
// obstacleOf: each of its obstacles' index in the world.
CollisionModel buildContactModel(const WorldSpec& w, const Model& model,
                                 std::vector<int>& obstacleOf) {
  const auto solid = [](const ObstacleSpec& o) { return o.solid; };
  if (std::none_of(w.obstacles.begin(), w.obstacles.end(), solid)) return {};
  CollisionModel c = loadCollisionModel(model, w.robot.urdf);
  c.selfPairs.clear();
  for (std::size_t k = 0; k < w.obstacles.size(); ++k) {
    const ObstacleSpec& o = w.obstacles[k];
    if (!o.solid) continue;
    c.addObstacle(o.name, o.shape, o.pose, o.motion);
    obstacleOf.push_back(static_cast<int>(k));
  }
  return c;
}

// Without the self-collision field, self pairs are only checked for contact: they move to a model
// of their own queried at kSelfContactRange, instead of at the fields' range where the many
// neighbouring links of an arm would all go through the narrow phase. Returns that model (no
// pairs when the field is on).
CollisionModel takeSelfPairs(CollisionModel& cmodel, bool selfField) {
  CollisionModel self;
  if (selfField) return self;
  self.geometries = cmodel.geometries;
  self.selfPairs = std::move(cmodel.selfPairs);
  cmodel.selfPairs.clear();
  return self;
}

bool selfFieldOn(const WorldSpec& w) {
  return w.fields.selfCollision.value_or(FieldOptions{}.selfCollision);
}

Barrier barrierFrom(const Barrier& base, const BarrierSpec& spec, const char* element) {
  return Barrier(spec.eta.value_or(base.eta()), spec.rho0.value_or(base.rho0()),
                 spec.forceCap.value_or(base.forceMax()), element);
}

// How long the field torques are held (FieldOptions::servoPeriod): the servo period, or the
// coefficient period when the fields run with the coefficients, on the plant's dt grid.
double fieldPeriod(const SimulationSpec& s) {
  double period = s.rates.servoRate > 0.0 ? 1.0 / s.rates.servoRate : 0.0;
  if (s.proximityWithCoefficients && s.rates.coefficientRate > 0.0)
    period = std::max(period, 1.0 / s.rates.coefficientRate);
  return std::max(1.0, std::ceil(period / s.dt - 1e-9)) * s.dt;
}

FieldOptions buildFieldOptions(const WorldSpec& w, const CollisionModel& cmodel) {
  const FieldSpec& f = w.fields;
  FieldOptions o;
  o.servoPeriod = fieldPeriod(w.simulation);
  if (f.stiffnessBound) o.stiffnessBound = *f.stiffnessBound;
  o.obstacle = barrierFrom(o.obstacle, f.obstacle, "fields");
  if (f.decoupled) o.mapping = *f.decoupled ? FieldMapping::Decoupled : FieldMapping::Jacobian;
  if (f.decoupledForceMax) o.decoupledForceMax = *f.decoupledForceMax;
  if (f.damping) {
    o.damping = *f.damping > 0.0;
    if (o.damping) o.dampingGain = *f.damping;
  }
  if (f.selfCollision) o.selfCollision = *f.selfCollision;
  o.self = barrierFrom(o.self, f.self, "fields.self_collision");
  if (f.jointLimits) o.jointLimits = *f.jointLimits;
  o.jointRevolute = barrierFrom(o.jointRevolute, f.jointLimit, "fields.joint_limits");
  for (std::size_t k = 0; k < w.obstacles.size(); ++k) {
    if (!w.obstacles[k].field) continue;
    o.obstacleOverrides.push_back(
        {static_cast<int>(k), barrierFrom(o.obstacle, *w.obstacles[k].field, "obstacles.field")});
  }
  checkFieldOptions(o, cmodel);
  return o;
}

std::optional<Trajectory> buildTrajectory(const WorldSpec& w) {
  if (!w.trajectory) return std::nullopt;
  const TrajectorySpec& t = *w.trajectory;
  switch (t.kind) {
    case TrajectoryKind::Figure8:
      return figure8(t.center, t.period, t.cycles, t.size, t.horizontal, t.vertical, t.orientation);
    case TrajectoryKind::Star:
      return star(t.center, t.period, t.size, t.horizontal, t.vertical, t.orientation);
    case TrajectoryKind::Step:
      return step(t.center, t.offset, t.duration, 0.0, t.orientation);
  }
  return std::nullopt;
}

// The world's control law on the controller's model (khatib: the attractor in goal mode).
std::unique_ptr<Controller> buildController(const WorldSpec& w, const Model& controlModel,
                                            const std::string& law, int frame, bool tracking) {
  const double servoPeriod =
      w.simulation.rates.servoRate > 0.0 ? 1.0 / w.simulation.rates.servoRate : w.simulation.dt;
  const ControllerConfig config = controllerConfig(w, controlModel, law, frame, servoPeriod);
  if (law == "multi_point") {
    // The task that follows the goals (app/world_tasks.hpp), the others held; the posture loop
    // critically damped at posture.omega (core/multi_point_controller.hpp).
    std::vector<PointTask> tasks;
    int follow = -1;
    for (const TaskSpec& t : w.tasks) {
      if (!t.hold) follow = static_cast<int>(tasks.size());
      tasks.push_back({controlModel.frameIndex(t.frame), t.type, config.gains});
    }
    const double omega = w.controller.postureOmega;
    return std::make_unique<MultiPointLaw>(controlModel, config, tasks, follow, w.robot.baseMode,
                                           omega * omega, 2.0 * omega);
  }
  if (law != "khatib") return makeController(law, controlModel, config);
  KhatibOptions k;
  k.attractor = !tracking;
  k.vMax = w.fields.vMax;
  if (w.fields.wMax) k.wMax = *w.fields.wMax;
  k.xi = w.controller.xi;
  const bool jointGoals = std::any_of(w.goals.begin(), w.goals.end(),
                                      [](const GoalSpec& g) { return g.joints.size() > 0; });
  k.nullSpaceGravity =
      w.controller.nullSpaceGravity.value_or(w.planner.mode != PlannerMode::Never || jointGoals);
  return std::make_unique<KhatibController>(controlModel, config, k);
}

// The servo step's model: the controller's model, the collision world and the fields at the
// world's rates, the proximity range wide enough for the clearance criterion too.
ServoModel buildServoModel(const WorldSpec& w, const Model& controlModel,
                           const CollisionModel& cmodel, const FieldOptions& fieldOptions) {
  ServoModel m(controlModel, cmodel, fieldOptions, w.simulation.dt, w.simulation.rates);
  m.range = std::max(m.range, w.success.minClearance.value_or(0.0));
  m.proximityWithCoefficients = w.simulation.proximityWithCoefficients;
  m.limitEffort = w.simulation.limitEffort;
  return m;
}

}  // namespace

struct Episode::State {
  State(const WorldSpec& w, const EpisodeOptions& options)
      : model(buildModel(w)),
        controlModel(buildControlModel(w, model)),
        law(lawOf(w, options)),
        frame(frameOf(w, model)),
        plant(model, plantOptions(w, model)),
        cmodel(buildCollision(w, controlModel)),
        selfModel(takeSelfPairs(cmodel, selfFieldOn(w))),
        truthCdata(cmodel),
        selfData(selfModel),
        truthSelfData(selfModel),
        fieldOptions(buildFieldOptions(w, cmodel)),
        truthData(model),
        trajectory(buildTrajectory(w)),
        controller(buildController(w, controlModel, law, frame, trajectory.has_value())),
        servoModel(buildServoModel(w, controlModel, cmodel, fieldOptions)),
        servo(servoModel, *controller),
        fieldData(servo.fields),
        targetData(controlModel),
        targetCdata(cmodel),
        momentumData(model) {
    separateTruth =
        w.simulation.noiseQ > 0.0 || w.simulation.noiseV > 0.0 || w.simulation.delay > 0.0;
    range = servoModel.range;
    separateSelf = !selfModel.selfPairs.empty();
    selfRange = separateSelf ? kSelfContactRange : range;
    duration = w.simulation.duration;
    totalSteps = std::lround(duration / w.simulation.dt);
    vMax = w.fields.vMax;
    wMax = w.fields.wMax.value_or(kInf);
    stall = {w.simulation.stallTime, w.simulation.stallSpeed, w.simulation.stallProgress};
    plannerSpec = w.planner;
    if (plannerSpec.mode != PlannerMode::Never) {
      checkPlannerOptions(plannerSpec.options);
      planCollision = buildCollision(w, model);  // every self pair, unlike cmodel
      // A seed of the episode's own unless the world fixes one; never 0 (OMPL's time seed).
      plannerSeed =
          plannerSpec.options.seed > 0
              ? plannerSpec.options.seed
              : static_cast<std::uint32_t>(streamSeed(w.simulation.seed, "plan") % 0xffffffffu) +
                    1u;
    }
    stopAtGoal = w.simulation.stopAtGoal;
    goals = w.goals;
    if (plannerSpec.goalRangeFraction > 0.0) findGoalConfigurations(w.robot.q0);

    q.resize(model.nq);
    v.resize(model.nv);
    saturatedLast.assign(model.nv, 0);
    bodyDistance.assign(model.nbodies, kInf);
    events.reserve(kEventCapacity);

    plant.reset(w.robot.q0, w.robot.v0, 0.0);
    buildContact(w);
    plant.measure(q, v);
    controller->reset(q, v);
    restPosture = controller->config().qRest;
    forwardKinematics(model, truthData, plant.q());
    segmentStart = framePlacement(model, truthData, frame).p;
    if (model.hasFloatingBase()) {
      forwardKinematics(model, momentumData, plant.q(), plant.v());
      momentum0 = spatialMomentum(model, momentumData);
    }
    clearance.distance = range;
    selfDistance = selfRange;

    record = options.record;
    if (record) {
      Recording& r = recording;
      r.period = w.simulation.recordEvery;
      r.nq = model.nq;
      r.nv = model.nv;
      r.nbodies = model.nbodies;
      const double rate = r.period > 0.0                       ? 1.0 / r.period
                          : w.simulation.rates.servoRate > 0.0 ? w.simulation.rates.servoRate
                                                               : 1.0 / w.simulation.dt;
      const double samples = std::ceil(duration * rate) + 2.0;
      if (samples > kMaxRecordedSamples) {
        throw LoadError(w.file, 0, "simulation.record_every",
                        "recording " + formatNumber(duration) + " s would take " +
                            formatNumber(samples) + " samples, more than the " +
                            formatNumber(kMaxRecordedSamples) + " a run file holds",
                        "set record_every to at least " +
                            formatNumber(duration / (kMaxRecordedSamples - 2.0)) +
                            " s, or shorten the duration");
      }
      // Reserved for the usual run; a longer one grows its recording as it goes.
      const std::size_t n = std::min(static_cast<std::size_t>(samples), kReservedSamples);
      r.t.reserve(n);
      r.q.reserve(n * model.nq);
      r.v.reserve(n * model.nv);
      r.tau.reserve(n * model.nv);
      r.hand.reserve(n * 7);
      r.reference.reserve(n * 3);
      r.goal.reserve(n);
      r.bodyDistance.reserve(n * model.nbodies);
      r.waypoint.reserve(n);
      r.pairBegin.reserve(n + 1);
      r.pairBegin.push_back(0);
      r.pairs.reserve(n * kPairsPerSample);
      r.sensors = static_cast<int>(w.sensors.size());
      r.wrench.reserve(n * 6 * w.sensors.size());
      r.forceTarget.reserve(n * 3);
    }
  }

  // The contact candidates, sensors and force rows of worlds/SCHEMA.md "Contact and force
  // control", allocated once.
  void buildContact(const WorldSpec& w) {
    contactModel = buildContactModel(w, model, contactObstacle);
    contactData = std::make_unique<CollisionData>(contactModel);
    contacts.resize(contactData->proximities.size());
    for (const int o : contactObstacle)
      contactMaterial.push_back(w.obstacles[static_cast<std::size_t>(o)].contact);
    for (const ObstacleSpec& o : w.obstacles) solidObstacle.push_back(o.solid ? 1 : 0);
    sensors.reserve(w.sensors.size());
    for (std::size_t k = 0; k < w.sensors.size(); ++k) {
      const SensorSpec& spec = w.sensors[k];
      const int f = model.frameIndex(spec.frame);
      if (f < 0) throw LoadError(w.file, 0, "sensors", "no frame '" + spec.frame + "'");
      sensors.emplace_back(model, f, spec.noise, spec.bandwidth, w.simulation.dt,
                           streamSeed(w.simulation.seed, "ftse") + k);
    }
    sensorOrigins.assign(sensors.size(), Vector3::Zero());
    forceGoals = std::any_of(w.goals.begin(), w.goals.end(),
                             [](const GoalSpec& g) { return g.force.has_value(); });
    khatib = dynamic_cast<KhatibController*>(controller.get());
    multiPoint = dynamic_cast<const MultiPointLaw*>(controller.get());
    for (std::size_t k = 0; k < w.tasks.size(); ++k) {
      if (!w.tasks[k].hold) continue;
      heldTasks.push_back({w.tasks[k].frame});
      heldTaskIndex.push_back(static_cast<int>(k));
      heldTaskFrame.push_back(model.frameIndex(w.tasks[k].frame));
      heldTaskType.push_back(w.tasks[k].type);
    }
    if (forceGoals && khatib == nullptr) {
      throw LoadError(w.file, 0, "--controller",
                      "'" + law + "' has no force rows for the force goals",
                      "run the world with the khatib law");
    }
    const int m = controller->operationalSpace().m;
    forceSelection = TaskVector::Ones(m);
    forceReferenceRows = TaskVector::Zero(m);
    forceSensedRows = TaskVector::Zero(m);
    handBegin = model.frames[static_cast<std::size_t>(frame)].body;
    handEnd = model.subtreeEnd[static_cast<std::size_t>(handBegin)];
  }

  // The contact candidates of the next plant step from the true state (truthData at plant.q()):
  // every link–solid-obstacle pair within kContactRange, its point on the link in the body frame,
  // and the sensor frames' origins there. Allocates nothing.
  void updateContacts(double t) {
    computeProximity(contactModel, *contactData, truthData, kContactRange, t);
    contactCount = contactData->count;
    for (int k = 0; k < contactCount; ++k) {
      const Proximity& p = contactData->proximities[static_cast<std::size_t>(k)];
      ContactPoint& c = contacts[static_cast<std::size_t>(k)];
      c.body = p.body;
      c.point = truthData.oMi[static_cast<std::size_t>(p.body)].actInvPoint(p.pointOnLink);
      c.surfacePoint = p.pointOnOther;
      c.normal = p.normal;
      c.surfaceVelocity = p.otherVelocity;
      c.material = contactMaterial[static_cast<std::size_t>(p.obstacle)];
    }
    plant.setContacts(
        std::span<ContactPoint>(contacts.data(), static_cast<std::size_t>(contactCount)));
    for (std::size_t k = 0; k < sensors.size(); ++k)
      sensorOrigins[k] = framePlacement(model, truthData, sensors[k].frame()).p;
  }

  // Whether proximity p is the intended contact of a force goal: the hand (the operational frame's
  // body and those below it) on a solid obstacle while a force goal is active, or until the hand
  // has left the surface after one. It is neither a collision nor a clearance.
  bool intendedContact(const Proximity& p) const {
    return (forceActive != nullptr || touching) && p.obstacle >= 0 &&
           solidObstacle[static_cast<std::size_t>(p.obstacle)] != 0 && p.body >= handBegin &&
           p.body < handEnd;
  }

  // The force rows at a servo tick (khatib (17-19)): on a new goal the selection and gains of its
  // force reference (or none), then F_d from its profile and F_s from the first sensor; the force
  // error (noise-free force, from `settle` after the first touch) and the contact losses.
  void updateForce(double t, bool goalMode) {
    const bool goalActive = goalMode && activeGoal < static_cast<int>(goals.size());
    const ForceGoalSpec* f = goalActive && currentGoal().force ? &*currentGoal().force : nullptr;
    if (f != forceActive) {
      forceActive = f;
      forceSelection.setOnes();
      if (f != nullptr) forceSelection.head<3>() = Vector3::Ones() - f->axes;
      khatib->setForceTask(forceSelection, Matrix3::Identity(), f != nullptr ? f->gain : 0.0,
                           f != nullptr ? f->damping : KhatibOptions{}.forceDamping);
      khatib->setAttractor(f == nullptr);
      forceStart = t;
      touched = false;
      forceReferenceRows.setZero();
      forceSensedRows.setZero();
      forceTarget.setZero();
    }
    const bool now = sensors.front().trueWrench().head<3>().squaredNorm() > 0.0;
    if (f == nullptr) {
      khatib->setForce(forceReferenceRows, forceSensedRows);
      touching = touching && now;  // lifting off after a force goal
      return;
    }
    forceTarget = forceReference(*f, t - forceStart);
    forceReferenceRows.head<3>() = forceTarget;
    forceSensedRows.head<3>() = sensors.front().wrench().head<3>();
    khatib->setForce(forceReferenceRows, forceSensedRows);
    const Vector3 sensed = sensors.front().trueWrench().head<3>();
    if (now && !touched) {
      touched = true;
      touchTime = t;
    }
    if (touched && touching && !now) ++contactLost;
    touching = now;
    if (touched && t >= touchTime + f->settle - 1e-12) {
      forceSquaredError += f->axes.cwiseProduct(forceTarget - sensed).squaredNorm();
      ++forceSamples;
    }
  }

  void addEvent(const Event& e) {
    if (events.size() < events.capacity()) {
      events.push_back(e);
    } else {
      ++eventsDropped;
    }
  }

  // The reference at time t (goal mode): the pose at the sequencer's target (the current
  // intermediate goal's, or the carrot's), or the goal's once the target is the final goal; the
  // null-space posture at that target.
  void goalReference(double t) {
    const GoalSpec& g = currentGoal();
    const bool carrot = following && sequencer.options().carrotSpeed > 0.0;
    const bool waypoint = following && (!sequencer.finalGoalActive() ||
                                        (carrot && sequencer.target() != sequencer.currentGoal()));
    SE3 carrotPose;
    if (waypoint && carrot) {
      forwardKinematics(controlModel, targetData, sequencer.target());
      carrotPose = framePlacement(controlModel, targetData, frame);
      controller->setRestPosture(sequencer.target());
      // Velocity feed-forward through the attractor (khatib (20)): its command is
      // ẋ_d = (Kp/Kd)(x_ref − x), so x_ref = x_c + (Kd/Kp) ẋ_c gives ẋ_d = ẋ_c + (Kp/Kd)(x_c − x)
      // and the hand keeps up with the moving carrot instead of trailing it by (Kd/Kp) ẋ_c; the
      // same on the angular rows. ẋ_c, ω_c: the carrot pose's change since the last tick.
      // A carrot placed anew (a new plan starts it at the arm) has no velocity: no feed-forward
      // from a step longer than the carrot moves in dt.
      const SE3 now = carrotPose;
      const double dt = t - carrotTime;
      const double moved = (sequencer.target() - lastCarrotQ).cwiseAbs().maxCoeff();
      if (carrotTime >= 0.0 && dt > 0.0 &&
          moved <= sequencer.options().carrotSpeed * dt * (1.0 + 1e-9)) {
        const TaskGains& k = controller->config().gains;
        carrotPose.p += k.Kd.cwiseQuotient(k.Kp).cwiseProduct(now.p - lastCarrot.p) / dt;
        const Eigen::AngleAxisd turn(Matrix3(now.R * lastCarrot.R.transpose()));
        // The hand's speed limits (v_max, w_max) bound the carrot's from the next tick: at the
        // joint speed where its pose would move at those speeds along its current direction.
        if (moved > 0.0) {
          const double linear = (now.p - lastCarrot.p).norm() / moved;  // [m/rad]
          const double angular = turn.angle() / moved;                  // [rad/rad]
          sequencer.limitCarrotSpeed(
              std::min(linear > 0.0 ? vMax / linear : kInf, angular > 0.0 ? wMax / angular : kInf));
        }
        const Vector3 lead = k.Ka.cwiseQuotient(k.Ko).cwiseProduct(turn.angle() * turn.axis()) / dt;
        if (lead.norm() > 0.0)
          carrotPose.R = Eigen::AngleAxisd(lead.norm(), lead.normalized()) * now.R;
      }
      lastCarrot = now;
      lastCarrotQ = sequencer.target();
      carrotTime = t;
    }
    const SE3* pose = !waypoint ? nullptr
                      : carrot  ? &carrotPose
                               : &waypointPoses[static_cast<std::size_t>(sequencer.currentIndex())];
    const Vector3& target = pose != nullptr ? pose->p : g.position;
    // A force goal's motion rows track the segment (khatib (19)), so that a stroke along a surface
    // stays on its line against friction; the attractor re-aims at the goal from wherever a
    // disturbance put the hand.
    if (law == "khatib" && !g.force) {
      reference = TaskReference{};
      reference.p = target;
    } else {
      const double d = (target - segmentStart).norm();
      reference = minimumJerk(segmentStart, target, 1.875 * d / vMax, t - segmentTime);
    }
    reference.orientation = pose != nullptr && g.orientation
                                ? Eigen::Quaterniond(pose->R)
                                : g.orientation.value_or(Eigen::Quaterniond::Identity());
  }

  // The goal test at a servo tick (worlds/SCHEMA.md "goals"); advances the active goal.
  void updateGoals(double t, const SE3& hand) {
    if (activeGoal >= static_cast<int>(goals.size())) return;
    const GoalSpec& g = goals[static_cast<std::size_t>(activeGoal)];
    bool inside =
        g.joints.size() > 0
            ? (plant.q() - g.joints).cwiseAbs().maxCoeff() <= g.jointTolerance
            : (g.force ? (hand.p - g.position).cwiseProduct(Vector3::Ones() - g.force->axes)
                       : Vector3(hand.p - g.position))
                      .norm() <= g.tolerance;
    if (inside && g.joints.size() == 0 && g.orientation &&
        controller->config().task == TaskType::Pose) {
      inside = Eigen::Quaterniond(hand.R).angularDistance(*g.orientation) <= g.orientationTolerance;
    }
    if (!inside) {
      insideSince = -1.0;
      return;
    }
    if (insideSince < 0.0) insideSince = t;
    if (t - insideSince < g.dwell - 1e-12) return;
    goalTimes.push_back(insideSince);
    Event e;
    e.time = insideSince;
    e.type = EventType::GoalReached;
    e.goal = activeGoal;
    addEvent(e);
    ++activeGoal;
    insideSince = -1.0;
    goalStarted = false;
  }

  void addGoalEvent(double t, EventType type, double value) {
    Event e;
    e.time = t;
    e.type = type;
    e.goal = activeGoal;
    e.value = value;
    addEvent(e);
  }

  const GoalSpec& currentGoal() const { return goals[static_cast<std::size_t>(activeGoal)]; }

  // The joint configuration the attractor is heading for: the current intermediate goal, or a
  // joint-space goal; null for a task-space goal approached directly.
  const VectorX* targetConfiguration() const {
    if (following) return &sequencer.currentGoal();
    const GoalSpec& g = currentGoal();
    return g.joints.size() > 0 ? &g.joints : nullptr;
  }

  // Goal-consistent ranges (fields addGoalRanges, addGoalJointRanges) at configuration c.
  void addRangesAt(const VectorX& c, double t) {
    forwardKinematics(controlModel, targetData, c);
    computeProximity(cmodel, targetCdata, targetData, range, t);
    addGoalRanges(cmodel, targetCdata, fieldOptions, plannerSpec.goalRangeFraction, fieldData);
    addGoalJointRanges(controlModel, c, fieldOptions, plannerSpec.goalRangeFraction, fieldData);
  }

  // The configurations of the task-space goals for their goal-consistent ranges, each the IK
  // solution (planner/ik.hpp) nearest the configuration of the goal before: the field's
  // equilibrium near a surface is then the goal itself (a goal 9 cm above a table with ρ0 = 12 cm
  // was held 4 cm off). Before the loop, since IK allocates.
  void findGoalConfigurations(const VectorX& q0) {
    VectorX previous = q0;
    for (const GoalSpec& g : goals) {
      goalConfigurations.emplace_back();
      if (g.joints.size() > 0) {
        previous = g.joints;
        continue;
      }
      IkOptions ik;
      ik.orientation = controller->config().task == TaskType::Pose && g.orientation.has_value();
      const SE3 pose{g.orientation.value_or(Eigen::Quaterniond::Identity()).toRotationMatrix(),
                     g.position};
      const std::vector<VectorX> solutions = ikSolutions(model, frame, pose, previous, ik);
      if (solutions.empty()) continue;
      goalConfigurations.back() = solutions.front();
      previous = solutions.front();
    }
  }

  // A new target (goal or intermediate goal) from time t: the null-space posture is its
  // configuration (the world's rest posture for a task-space goal); the min-jerk segment starts
  // at the hand; the field's ranges are made consistent with both ends of the way to it, the
  // configuration now and the target's (a task-space goal's IK configuration), so that neither
  // is held off by the field. Both ends at once: a range that grew back to ρ0 while a link sits
  // inside it would be a step in force that a light wrist at 225 Hz cannot take.
  void targetChanged(double t, const Vector3& handPosition) {
    segmentStart = handPosition;
    segmentTime = t;
    const VectorX* target = targetConfiguration();
    controller->setRestPosture(target != nullptr ? *target : restPosture);
    clearGoalRanges(fieldData);
    const bool taskGoal = target == nullptr && !goalConfigurations.empty() &&
                          goalConfigurations[static_cast<std::size_t>(activeGoal)].size() > 0;
    if (taskGoal) target = &goalConfigurations[static_cast<std::size_t>(activeGoal)];
    if (target != nullptr && plannerSpec.goalRangeFraction > 0.0) {
      addRangesAt(q, t);
      addRangesAt(*target, t);
    }
    // A force goal's contact is intended: the hand's pairs with the solid obstacles lose their
    // FIRAS barrier (it would push the hand off the surface it is to press on); every other link
    // keeps its barrier, and the hand keeps those of the field-only obstacles.
    if (currentGoal().force) {
      const std::size_t nobstacles = cmodel.obstacles.size();
      for (std::size_t g = 0; g < cmodel.geometries.size(); ++g) {
        const int body = cmodel.geometries[g].body;
        if (body < handBegin || body >= handEnd) continue;
        for (std::size_t o = 0; o < nobstacles; ++o)
          if (solidObstacle[o] != 0) fieldData.pairRange[g * nobstacles + o] = 0.0;
      }
    }
    // An occupancy map is one obstacle for a whole room: its distance at a task-space goal (the
    // table under the hand) says nothing of the parts passed on the way (a pillar), which must
    // keep their full barrier. Waypoints, 0.15 rad apart, keep the compression local.
    if (taskGoal) {
      const std::size_t nobstacles = cmodel.obstacles.size();
      for (std::size_t o = 0; o < nobstacles; ++o) {
        if (cmodel.obstacles[o].shape.type != ShapeType::OccupancyMap) continue;
        for (std::size_t g = 0; g < cmodel.geometries.size(); ++g)
          fieldData.pairRange[g * nobstacles + o] = kInf;
      }
    }
  }

  // The joint-space goals of the current goal: itself, or the IK solutions of its pose nearest
  // first (planner/ik.hpp; position only for a position task or a goal without orientation).
  std::vector<VectorX> jointGoals() const {
    const GoalSpec& g = currentGoal();
    if (g.joints.size() > 0) return {g.joints};
    IkOptions ik;
    ik.orientation = controller->config().task == TaskType::Pose && g.orientation.has_value();
    ik.seed = plannerSeed;
    const SE3 pose{g.orientation.value_or(Eigen::Quaterniond::Identity()).toRotationMatrix(),
                   g.position};
    return ikSolutions(model, frame, pose, q, ik);
  }

  // auto mode: is the straight joint-space segment to the (nearest) joint goal blocked?
  bool straightRouteBlocked(double t) {
    const std::vector<VectorX> targets = jointGoals();
    if (targets.empty()) return false;  // no IK solution: nothing to check, the field goes
    PlannerOptions o = plannerSpec.options;
    o.clearance = 0.0;
    JointSpacePlanner planner(model, *planCollision, o);
    return !planner.checkMotion(q, targets.front(), t);
  }

  // Plans from the measured state at time t (obstacles where they are at t) and, on success,
  // follows the plan's intermediate goals. When no route keeps the planning clearance (a start or
  // goal closer than it to something, as where the field held the arm, or a narrow passage), it
  // plans again at clearance 0.
  void plan(double t, bool afterStall, const Vector3& handPosition) {
    PlanRecord record;
    record.time = t;
    record.goal = activeGoal;
    record.afterStall = afterStall;
    const std::vector<VectorX> targets = jointGoals();
    PlanResult result;
    if (targets.empty()) {
      result.status = "no IK solution for the goal pose";
    } else {
      PlannerOptions o = plannerSpec.options;
      o.seed = plannerSeed + static_cast<std::uint32_t>(plans.size());
      for (;;) {
        JointSpacePlanner planner(model, *planCollision, o);
        result = planner.plan(q, targets, t);
        record.planningTime += result.totalTime;
        record.clearance = o.clearance;
        if (result.success || o.clearance == 0.0) break;
        o.clearance = 0.0;
      }
    }
    record.success = result.success;
    record.status = result.status;
    planningTime += record.planningTime;
    if (afterStall) ++goalReplans;
    if (!result.success) {
      plans.push_back(std::move(record));
      addGoalEvent(t, EventType::PlanFailed, plans.back().planningTime);
      if (following) {
        sequencer.reportReplanFailure(t);
      } else if (plannerSpec.waypointSpeed > 0.0 && currentGoal().joints.size() > 0) {
        // No route to a joint goal: the carrot slides along the straight joint-space segment
        // instead of the posture being pulled across the whole way at once (that asked 924 N·m
        // of the Panda's joint 2 at t = 0 in table_under_pick/0013); a stall on it plans again.
        sequencer.setGoals(intermediateGoals({q, currentGoal().joints}, plannerSpec.waypointStep),
                           t);
        carrotTime = -1.0;
        lastCarrotQ = q;
        following = true;
        straight = true;
        targetChanged(t, handPosition);
      }
      return;
    }
    record.waypoints = intermediateGoals(result.path, plannerSpec.waypointStep);
    waypointPoses = goalPoses(model, frame, record.waypoints);
    for (const SE3& pose : waypointPoses) record.positions.push_back(pose.p);
    record.firstWaypoint = waypointCount;
    followedFirst = waypointCount;
    waypointCount += static_cast<int>(record.waypoints.size());
    sequencer.setGoals(record.waypoints, t);
    straight = false;
    carrotTime = -1.0;
    lastCarrotQ = q;  // sized here, where planning allocates anyway
    following = true;
    if (afterStall) ++replans;
    plans.push_back(std::move(record));
    addGoalEvent(t, afterStall ? EventType::Replan : EventType::Plan, plans.back().planningTime);
    targetChanged(t, handPosition);
  }

  // The start of goal `activeGoal` at time t: straight to it, or along a plan (planner.enabled
  // always; auto when the straight joint-space route is blocked).
  void startGoal(double t, const Vector3& handPosition) {
    goalStarted = true;
    following = false;
    straight = false;
    gaveUp = false;
    goalReplans = 0;
    directStall.restart(t);
    directStalled = false;
    SequencerOptions o;
    o.waypointTolerance = plannerSpec.waypointTolerance;
    o.carrotSpeed = plannerSpec.waypointSpeed;
    const GoalSpec& g = currentGoal();
    o.goalTolerance = g.joints.size() > 0 ? g.jointTolerance : o.goalTolerance;
    o.holdTime = g.dwell;
    o.stallTime = stall.time;
    o.minProgress = plannerSpec.stallProgress;       // stallCommand: on the joint speed [rad/s]
    o.maxReplans = std::numeric_limits<int>::max();  // counted here, per goal
    sequencer = GoalSequencer(o);
    targetChanged(t, handPosition);
    if (plannerSpec.mode == PlannerMode::Always ||
        (plannerSpec.mode == PlannerMode::Auto && straightRouteBlocked(t))) {
      plan(t, false, handPosition);
    }
  }

  // One servo tick of the goal sequence after the goal test: intermediate goals switched by
  // tolerance, stalls detected (planner/ StallWatch: on the joint-space way to an intermediate
  // goal, or on the hand's distance to a goal approached directly) and answered by a replan
  // while the world allows one.
  void sequenceGoals(double t, const SE3& hand) {
    if (!goalStarted) startGoal(t, hand.p);
    const double speed = controller->taskState().pd.norm();
    const bool replanAllowed =
        plannerSpec.mode != PlannerMode::Never && goalReplans < plannerSpec.maxReplans;
    if (following) {
      const int before = sequencer.currentIndex();
      // In joint space: the wrist may still be turning (null space) with the hand at rest.
      const SequencerStatus status = sequencer.update(t, q, v.norm());
      if (sequencer.currentIndex() != before) targetChanged(t, hand.p);
      if (status == SequencerStatus::ReplanNeeded && !gaveUp) {
        ++stalls;
        addGoalEvent(t, EventType::Stall, sequencer.events().back().distance);
        if (replanAllowed) {
          plan(t, true, hand.p);
        } else {
          gaveUp = true;
        }
      }
      return;
    }
    if (insideSince >= 0.0 || directStalled) return;  // holding at the goal, or stalled
    const double distance = (hand.p - currentGoal().position).norm();
    if (directStall.update(t, distance, speed, stall)) {
      directStalled = true;
      ++stalls;
      addGoalEvent(t, EventType::Stall, distance);
      if (replanAllowed) plan(t, true, hand.p);
    }
  }

  // Contacts, clearance and per-body distances of the true state's proximities: the obstacle
  // (and self) pairs of `c`, the self pairs of `self` when they are kept apart.
  void evaluateProximities(double t, const CollisionData& c, const CollisionData* self) {
    std::fill(bodyDistance.begin(), bodyDistance.end(), kInf);
    const Proximity* firstContact = nullptr;
    for (const CollisionData* set : {&c, self}) {
      if (set == nullptr) continue;
      for (int k = 0; k < set->count; ++k) {
        const Proximity& p = set->proximities[static_cast<std::size_t>(k)];
        bodyDistance[static_cast<std::size_t>(p.body)] =
            std::min(bodyDistance[static_cast<std::size_t>(p.body)], p.distance);
        if (intendedContact(p)) continue;
        if (p.obstacle < 0) {
          const int other = cmodel.geometries[static_cast<std::size_t>(p.otherGeometry)].body;
          bodyDistance[static_cast<std::size_t>(other)] =
              std::min(bodyDistance[static_cast<std::size_t>(other)], p.distance);
          selfDistance = std::min(selfDistance, p.distance);
        } else if (p.distance < clearance.distance) {
          clearance.distance = p.distance;
          clearance.geometry = p.geometry;
          clearance.obstacle = p.obstacle;
          clearance.time = t;
        }
        if (p.distance <= 0.0 && firstContact == nullptr) firstContact = &p;
      }
    }
    if (firstContact != nullptr && !inContact) {
      ++collisions;
      Event e;
      e.time = t;
      e.type = EventType::Collision;
      e.body = firstContact->body;
      e.obstacle = firstContact->obstacle;
      if (firstContact->otherGeometry >= 0) {
        e.otherBody = cmodel.geometries[static_cast<std::size_t>(firstContact->otherGeometry)].body;
      }
      e.value = firstContact->distance;
      addEvent(e);
    }
    inContact = firstContact != nullptr;
  }

  void recordSample(double t, const SE3& hand) {
    Recording& r = recording;
    r.t.push_back(t);
    const VectorX& qt = plant.q();
    const VectorX& vt = plant.v();
    for (int k = 0; k < model.nq; ++k) r.q.push_back(qt[k]);
    for (int k = 0; k < model.nv; ++k) r.v.push_back(vt[k]);
    for (int k = 0; k < model.nv; ++k) r.tau.push_back(servo.applied[k]);
    const Eigen::Quaterniond o(hand.R);
    for (const double x : {hand.p.x(), hand.p.y(), hand.p.z(), o.w(), o.x(), o.y(), o.z()}) {
      r.hand.push_back(x);
    }
    for (int k = 0; k < 3; ++k) r.reference.push_back(reference.p[k]);
    const bool goalActive = !trajectory && activeGoal < static_cast<int>(goals.size());
    r.goal.push_back(goalActive ? activeGoal : -1);
    r.waypoint.push_back(
        goalActive && following && !straight ? followedFirst + sequencer.currentIndex() : -1);
    for (const double d : bodyDistance) r.bodyDistance.push_back(d);
    for (const ForceTorqueSensor& sensor : sensors)
      for (int k = 0; k < 6; ++k) r.wrench.push_back(sensor.wrench()[k]);
    for (int k = 0; k < 3; ++k) r.forceTarget.push_back(forceTarget[k]);
    for (int k = 0; k < fieldData.status.activePairs; ++k) {
      const PairField& f = fieldData.forces[static_cast<std::size_t>(k)];
      RecordedPair p;
      p.body = f.body;
      p.obstacle = f.obstacle;
      p.otherBody = f.otherBody;
      p.distance = f.distance;
      p.pointOnLink = f.point;
      p.pointOnOther =
          servo.collision.proximities[static_cast<std::size_t>(f.proximity)].pointOnOther;
      p.force = f.force;
      r.pairs.push_back(p);
    }
    r.pairBegin.push_back(static_cast<int>(r.pairs.size()));
  }

  // The held tasks' deviations on the true state (truthData at plant.q()).
  void trackHeldTasks() {
    for (std::size_t k = 0; k < heldTasks.size(); ++k) {
      const TaskReference& held =
          multiPoint->references()[static_cast<std::size_t>(heldTaskIndex[k])];
      const SE3 X = framePlacement(model, truthData, heldTaskFrame[k]);
      HeldTaskError& e = heldTasks[k];
      if (heldTaskType[k] != TaskType::Orientation)
        e.position = std::max(e.position, (X.p - held.p).norm());
      if (heldTaskType[k] != TaskType::Position)
        e.orientation =
            std::max(e.orientation, Eigen::Quaterniond(X.R).angularDistance(held.orientation));
    }
  }

  // One servo tick: the goal driver sets the reference (and, on a new target, the posture and the
  // field ranges), the servo step computes the torque (fields/servo_step.hpp), the evaluation
  // reads the proximities of the true state.
  void servoTick(double t) {
    plant.measure(q, v);
    const SE3 hand = framePlacement(model, truthData, frame);
    const bool goalMode = !trajectory.has_value();
    if (goalMode) {
      updateGoals(t, hand);
      if (activeGoal < static_cast<int>(goals.size())) {
        sequenceGoals(t, hand);
        goalReference(t);
      }
    } else {
      reference = trajectory->at(t);
    }
    if (forceGoals) updateForce(t, goalMode);
    const ServoStatus status = servoStep(servoModel, servo, q, v, reference, t);
    ++servoStatusTicks[static_cast<std::size_t>(status)];
    if (multiPoint != nullptr) trackHeldTasks();
    if (status == ServoStatus::NonFinite) ++nonFiniteTicks;

    // Evaluation on the true state, with the proximity set: contacts, clearance, self distance.
    // Without sensor noise the step's proximities are the true state's (the plant's kinematics
    // are the controller model's, core/model_error.hpp).
    if (servo.proximityTick) {
      CollisionData& obstacles = separateTruth ? truthCdata : servo.collision;
      CollisionData& self = separateTruth ? truthSelfData : selfData;
      if (separateTruth) computeProximity(cmodel, obstacles, truthData, range, t);
      if (separateSelf) computeProximity(selfModel, self, truthData, selfRange, t);
      evaluateProximities(t, obstacles, separateSelf ? &self : nullptr);
    }

    if (!goalMode) {
      const double error = (reference.p - hand.p).norm();
      maxTrackingError = std::max(maxTrackingError, error);
      sumSquaredError += error * error;
      ++trackingSamples;
    }
    if (record && (recording.period <= 0.0 || t >= nextRecord - 1e-9)) {
      recordSample(t, hand);
      nextRecord += recording.period;
    }
    if (goalMode && stopAtGoal && activeGoal >= static_cast<int>(goals.size())) finished = true;
  }

  // The applied base wrench a[0..5] and the momentum at the state after the step.
  void trackBase(const VectorX& a) {
    maxBaseWrench = std::max(maxBaseWrench, a.head<6>().cwiseAbs().maxCoeff());
    forwardKinematics(model, momentumData, plant.q(), plant.v());
    const Force drift = spatialMomentum(model, momentumData) - momentum0;
    linearMomentumDrift = std::max(linearMomentumDrift, drift.head<3>().norm());
    angularMomentumDrift = std::max(angularMomentumDrift, drift.tail<3>().norm());
  }

  bool step() {
    if (finished) return false;
    if (steps >= totalSteps) {
      finished = true;
      return false;
    }
    const double t = plant.time();
    const bool servoDue = servo.schedule.servoDue(t);
    const bool contactTick = !contacts.empty() || !sensors.empty();
    // The true state's kinematics, once for the contacts and the servo tick's evaluation.
    if (servoDue || contactTick) forwardKinematics(model, truthData, plant.q());
    if (contactTick) updateContacts(t);
    if (servoDue) {
      servoTick(t);
      if (finished) return false;
    }
    if (plant.step(servo.tau) != StepStatus::Ok) {
      diverged = true;
      Event e;
      e.time = t;
      e.type = EventType::NonFinite;
      addEvent(e);
      finished = true;
      return false;
    }
    ++steps;
    const std::span<const ContactPoint> touching(contacts.data(),
                                                 static_cast<std::size_t>(contactCount));
    for (std::size_t k = 0; k < sensors.size(); ++k) sensors[k].update(touching, sensorOrigins[k]);
    if (plant.constraintViolation().size() > 0) {
      maxViolation = std::max(maxViolation, plant.constraintViolation().cwiseAbs().maxCoeff());
    }
    const VectorX& a = plant.appliedTorque();
    for (int k = 0; k < model.nv; ++k) {
      const double m = std::abs(a[k]);
      if (m > peakTorque) {
        peakTorque = m;
        peakJoint = k;
      }
    }
    if (model.hasFloatingBase()) trackBase(a);
    for (int k = 0; k < model.nv; ++k) {
      // The servo step's saturation (ServoData::applied), held until the next servo tick.
      const bool saturated = servo.applied[k] != servo.tau[k];
      if (saturated && !saturatedLast[static_cast<std::size_t>(k)]) {
        Event e;
        e.time = t;
        e.type = EventType::Saturation;
        e.joint = k;
        e.value = servo.tau[k];
        addEvent(e);
      }
      saturatedLast[static_cast<std::size_t>(k)] = saturated ? 1 : 0;
    }
    return true;
  }

  Model model;
  Model controlModel;
  std::string law;
  int frame;
  Plant plant;
  CollisionModel cmodel, selfModel;
  CollisionData truthCdata, selfData, truthSelfData;
  FieldOptions fieldOptions;
  Data truthData;
  std::optional<Trajectory> trajectory;
  std::unique_ptr<Controller> controller;
  ServoModel servoModel;
  ServoData servo;       ///< the controller's Data at the measured state, proximities, fields
  FieldData& fieldData;  ///< servo.fields: the goal driver sets its ranges
  std::vector<GoalSpec> goals;

  bool separateTruth = false;
  bool separateSelf = false;  ///< self pairs in selfModel, checked for contact only
  double selfRange = 0.0;     ///< [m]
  double range = 0.0, duration = 0.0, vMax = 0.3;
  double wMax = kInf;  ///< [rad/s] fields.w_max (the carrot's hand speed bound)
  StallOptions stall;
  bool stopAtGoal = true, record = false;
  long totalSteps = 0, steps = 0;

  VectorX q, v;
  TaskReference reference;

  // Goals.
  int activeGoal = 0;
  double insideSince = -1.0;
  Vector3 segmentStart = Vector3::Zero();
  double segmentTime = 0.0;
  std::vector<double> goalTimes;
  VectorX restPosture;  ///< the world's null-space posture (task-space goals approached directly)
  /// Per goal: the IK configuration nearest the previous goal's (q0 for the first) of a task-space
  /// goal, where its goal-consistent ranges are taken; empty for a joint goal or without IK.
  std::vector<VectorX> goalConfigurations;
  bool goalStarted = false;  ///< startGoal ran for activeGoal
  StallWatch directStall;    ///< a goal approached directly
  bool directStalled = false;
  int stalls = 0;

  // Planner (khatib §6) and the intermediate goals of the current plan.
  PlannerSpec plannerSpec;
  std::optional<CollisionModel> planCollision;
  std::uint32_t plannerSeed = 1;
  GoalSequencer sequencer;
  bool following = false;  ///< the attractor follows the sequencer's intermediate goals
  bool straight = false;   ///< … those of the straight joint segment, no plan's waypoints
  bool gaveUp = false;     ///< stalled on the plan with no replans left
  int goalReplans = 0;     ///< plans after a stall for activeGoal
  std::vector<SE3> waypointPoses;
  SE3 lastCarrot;            ///< the carrot's pose at the last tick (its velocity feed-forward)
  double carrotTime = -1.0;  ///< [s] that tick; −1: none since the last plan
  VectorX lastCarrotQ;       ///< the carrot's configuration at that tick
  int waypointCount = 0;     ///< waypoints of every plan so far
  int followedFirst = 0;     ///< numbering of the followed plan's first waypoint
  std::vector<PlanRecord> plans;
  int replans = 0;
  double planningTime = 0.0;
  Data targetData;            ///< kinematics at a target configuration (goal ranges)
  CollisionData targetCdata;  ///< its proximities

  // Evaluation.
  struct Clearance {
    double distance = 0.0;
    int geometry = -1, obstacle = -1;
    double time = -1.0;
  } clearance;
  double selfDistance = 0.0;
  bool inContact = false;
  int collisions = 0;
  std::vector<double> bodyDistance;
  double peakTorque = 0.0;
  double maxViolation = 0.0;  ///< max |φ| over the plant steps [m, rad]
  int peakJoint = -1;
  // Floating base: the largest applied base wrench component and the momentum's drift from its
  // start (conserved with zero gravity and no external force, abiko (1-2)), on momentumData.
  Data momentumData;
  Force momentum0 = Force::Zero();
  double maxBaseWrench = 0.0, linearMomentumDrift = 0.0, angularMomentumDrift = 0.0;
  std::vector<char> saturatedLast;
  double maxTrackingError = 0.0, sumSquaredError = 0.0;
  long trackingSamples = 0;
  long nonFiniteTicks = 0;
  std::array<long, kServoStatusCount> servoStatusTicks{};
  bool diverged = false;
  bool finished = false;

  std::vector<Event> events;
  long eventsDropped = 0;
  Recording recording;
  double nextRecord = 0.0;
  double wallTime = 0.0;

  // Contact in the plant, sensors and force goals (worlds/SCHEMA.md "Contact and force control").
  std::vector<int> contactObstacle;              ///< contactModel's obstacle → world obstacle
  std::vector<ContactMaterial> contactMaterial;  ///< per contactModel obstacle
  CollisionModel contactModel;  ///< plant-model link geometry and the solid obstacles
  std::unique_ptr<CollisionData> contactData;
  std::vector<ContactPoint> contacts;  ///< capacity: every contact pair; the first contactCount
  int contactCount = 0;
  std::vector<char> solidObstacle;  ///< per world obstacle
  std::vector<ForceTorqueSensor> sensors;
  std::vector<Vector3> sensorOrigins;  ///< each sensor frame's origin at the step's start [m]
  KhatibController* khatib = nullptr;  ///< the law, when it is the khatib law
  const MultiPointLaw* multiPoint = nullptr;  ///< the law, when the world has `tasks:`
  std::vector<HeldTaskError> heldTasks;
  std::vector<int> heldTaskIndex, heldTaskFrame;  ///< per held task: its task, its plant frame
  std::vector<TaskType> heldTaskType;
  int handBegin = 0, handEnd = 0;  ///< the operational frame's body subtree [begin, end)
  bool forceGoals = false;
  const ForceGoalSpec* forceActive = nullptr;  ///< the active goal's force reference
  TaskVector forceSelection, forceReferenceRows, forceSensedRows;
  Vector3 forceTarget = Vector3::Zero();  ///< F_d now [N]
  double forceStart = 0.0, touchTime = 0.0;
  bool touched = false, touching = false;
  double forceSquaredError = 0.0;
  long forceSamples = 0;
  int contactLost = 0;
};

Episode::Episode(const WorldSpec& world, const EpisodeOptions& options)
    : world_(world), s_(std::make_unique<State>(world_, options)) {
  s_->goalTimes.reserve(world_.goals.size());
}

Episode::~Episode() = default;

bool Episode::step() { return s_->step(); }

double Episode::time() const { return s_->plant.time(); }

const Model& Episode::model() const { return s_->model; }

const CollisionModel& Episode::collisionModel() const { return s_->cmodel; }

EpisodeResult Episode::run() {
  const auto start = std::chrono::steady_clock::now();
  while (s_->step()) {
  }
  s_->wallTime += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result();
}

EpisodeResult Episode::result() const {
  const State& s = *s_;
  const WorldSpec& w = world_;
  EpisodeResult r;
  r.world = w.name;
  r.file = w.file;
  r.controller = s.law;
  r.seed = w.simulation.seed;
  r.expectFailure = w.success.expectFailure;
  r.goals = static_cast<int>(w.goals.size());
  r.reached = static_cast<int>(s.goalTimes.size());
  r.goalTimes = s.goalTimes;
  r.timeToGoal = r.goals > 0 && r.reached == r.goals ? s.goalTimes.back() : -1.0;
  r.collisions = s.collisions;
  r.clearanceRange = s.range;
  r.minClearance = s.clearance.distance;
  if (s.clearance.geometry >= 0) {
    r.clearanceLink = s.cmodel.geometries[static_cast<std::size_t>(s.clearance.geometry)].link;
    r.clearanceObstacle = s.cmodel.obstacles[static_cast<std::size_t>(s.clearance.obstacle)].name;
    r.clearanceTime = s.clearance.time;
  }
  r.minSelfDistance = s.selfDistance;
  r.selfRange = s.selfRange;
  r.peakTorque = s.peakTorque;
  r.baseMode = w.robot.baseMode;
  r.maxBaseWrench = s.maxBaseWrench;
  r.linearMomentumDrift = s.linearMomentumDrift;
  r.angularMomentumDrift = s.angularMomentumDrift;
  r.heldTasks = s.heldTasks;
  r.constrained = !w.constraints.empty();
  r.maxConstraintViolation = s.maxViolation;
  r.passive = !w.robot.passive.joints.empty();
  r.maxPassiveTorque = s.plant.maxPassiveCommand();
  if (s.peakJoint >= 0) r.peakTorqueJoint = s.model.jointName[s.model.bodyOfDof[s.peakJoint]];
  r.saturations = s.plant.saturations();
  r.jointStops = s.plant.limitStops();
  r.servoStatusTicks = s.servoStatusTicks;
  r.stalls = s.stalls;
  r.plans = s.plans;
  r.replans = s.replans;
  r.planningTime = s.planningTime;
  r.maxTrackingError = s.maxTrackingError;
  r.rmsTrackingError =
      s.trackingSamples > 0 ? std::sqrt(s.sumSquaredError / s.trackingSamples) : 0.0;
  r.forceGoals = s.forceGoals;
  r.forceRmsError = s.forceSamples > 0 ? std::sqrt(s.forceSquaredError / s.forceSamples) : 0.0;
  r.contactLost = s.contactLost;
  r.diverged = s.diverged || s.nonFiniteTicks > 0;
  r.simTime = s.plant.time();
  r.wallTime = s.wallTime;
  r.realTimeFactor = s.wallTime > 0.0 ? r.simTime / s.wallTime : 0.0;
  r.events = s.events;
  r.eventsDropped = s.eventsDropped;
  r.recording = s.recording;

  // The success criteria of worlds/SCHEMA.md "success".
  const SuccessSpec& c = w.success;
  if (r.diverged) r.failures.push_back("the simulation produced a non-finite value");
  if (c.reachGoals && r.goals > 0) {
    const double within = c.within.value_or(w.simulation.duration);
    if (r.reached < r.goals) {
      r.failures.push_back("goal " + std::to_string(r.reached + 1) + " of " +
                           std::to_string(r.goals) + " not reached");
    } else if (r.timeToGoal > within + 1e-9) {
      r.failures.push_back("last goal reached at " + fixed(r.timeToGoal, 3) + " s, after " +
                           fixed(within, 3) + " s");
    }
  }
  if (c.noCollision && r.collisions > 0) {
    r.failures.push_back(std::to_string(r.collisions) + " collision" +
                         (r.collisions > 1 ? "s" : ""));
  }
  if (c.minClearance && r.minClearance < *c.minClearance) {
    r.failures.push_back("clearance " + fixed(r.minClearance, 4) + " m < " +
                         fixed(*c.minClearance, 4) + " m (" + r.clearanceLink + " to " +
                         r.clearanceObstacle + " at " + fixed(r.clearanceTime, 3) + " s)");
  }
  if (c.noSaturation && r.saturations > 0) {
    r.failures.push_back(std::to_string(r.saturations) + " saturated joint-ticks");
  }
  if (c.maxTrackingError && r.maxTrackingError > *c.maxTrackingError) {
    r.failures.push_back("tracking error " + fixed(r.maxTrackingError, 4) + " m > " +
                         fixed(*c.maxTrackingError, 4) + " m");
  }
  if (c.rmsTrackingError && r.rmsTrackingError > *c.rmsTrackingError) {
    r.failures.push_back("RMS tracking error " + fixed(r.rmsTrackingError, 4) + " m > " +
                         fixed(*c.rmsTrackingError, 4) + " m");
  }
  if (c.maxForceRmsError && r.forceRmsError > *c.maxForceRmsError) {
    r.failures.push_back("force RMS error " + fixed(r.forceRmsError, 3) + " N > " +
                         fixed(*c.maxForceRmsError, 3) + " N");
  }
  r.success = r.failures.empty();
  return r;
}

EpisodeResult runEpisode(const WorldSpec& world, std::uint64_t seed,
                         const EpisodeOptions& options) {
  Episode episode(instantiateWorld(world, seed), options);
  return episode.run();
}

}  // namespace cosmos
