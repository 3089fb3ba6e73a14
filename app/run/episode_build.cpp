// Everything an episode builds once from its world before the loop: the plant and control models,
// the plant's options (noise, delay, pushes, passive joints), the law and its configuration, the
// collision models (obstacles, self pairs, solid obstacles for contact), the field options, the
// servo step's model, the reserved recording, and the contact candidates, sensors and force rows.

#include "app/run/episode_state.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

#include "app/output/format.hpp"
#include "app/run/posture_gains.hpp"
#include "app/world/world_constraints.hpp"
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

namespace cosmos {

namespace {

constexpr std::size_t kEventCapacity = 4096;
constexpr std::size_t kPairsPerSample = 8;
constexpr std::size_t kContactsPerSample = 4;  // a hand on a surface: a few points at a time
// A run file holds at most 10^7 samples (several GB in memory); the first 2^16 are reserved.
constexpr double kMaxRecordedSamples = 1e7;
constexpr std::size_t kReservedSamples = std::size_t{1} << 16;
constexpr double kSelfContactRange = 1e-3;  // [m], self pairs without the self field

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
// (app/run/posture_gains.hpp) unless the world gives them.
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
    // Every task row: the law leaves those an active constraint holds to it (holdsTaskRow).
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
    // The task that follows the goals (app/world/world_tasks.hpp), the others held; the posture
    // loop critically damped at posture.omega (core/multi_point_controller.hpp).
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

Episode::State::State(const WorldSpec& w, const EpisodeOptions& options)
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
  carrotJointSpeed = kCarrotJointSpeedFraction * controlModel.velocityLimit;
  carrotJointBound = carrotJointSpeed;
  stall = {w.simulation.stallTime, w.simulation.stallSpeed, w.simulation.stallProgress};
  plannerSpec = w.planner;
  if (plannerSpec.mode != PlannerMode::Never) {
    checkPlannerOptions(plannerSpec.options);
    planCollision = buildCollision(w, model);  // every self pair, unlike cmodel
    // A seed of the episode's own unless the world fixes one; never 0 (OMPL's time seed).
    plannerSeed =
        plannerSpec.options.seed > 0
            ? plannerSpec.options.seed
            : static_cast<std::uint32_t>(streamSeed(w.simulation.seed, "plan") % 0xffffffffu) + 1u;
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
      throw LoadError(
          w.file, 0, "simulation.record_every",
          "recording " + formatNumber(duration) + " s would take " + formatNumber(samples) +
              " samples, more than the " + formatNumber(kMaxRecordedSamples) + " a run file holds",
          "set record_every to at least " + formatNumber(duration / (kMaxRecordedSamples - 2.0)) +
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
    r.contact = std::any_of(w.obstacles.begin(), w.obstacles.end(),
                            [](const ObstacleSpec& o) { return o.solid; });
    if (r.contact) {
      r.contactBegin.reserve(n + 1);
      r.contactBegin.push_back(0);
      r.contacts.reserve(n * kContactsPerSample);
    }
    r.constraintRows = static_cast<int>(plant.constraintForces().size());
    r.constraintForce.reserve(n * static_cast<std::size_t>(r.constraintRows));
  }
}

// The contact candidates, sensors and force rows of worlds/SCHEMA.md "Contact and force
// control", allocated once.
void Episode::State::buildContact(const WorldSpec& w) {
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

}  // namespace cosmos
