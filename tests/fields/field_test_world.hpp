// The PUMA 560 and its collision geometry for the fields suites, with one call that runs the
// avoidance stages of a step (kinematics → proximity → fields) at a state.
#pragma once

#include <string>

#include "collision/collision_model.hpp"
#include "core/jacobian.hpp"
#include "core/urdf.hpp"
#include "fields/fields.hpp"

namespace cosmos::test {

inline const std::string kPumaUrdf = std::string(COSMOS_ROBOTS_DIR) + "/puma560.urdf";

inline SE3 translation(const Vector3& p) { return {Matrix3::Identity(), p}; }
inline SE3 translation(double x, double y, double z) { return translation(Vector3(x, y, z)); }

/// A configuration of the PUMA 560 away from its joint limits and singularities: upper arm raised,
/// forearm forward, wrist bent.
inline VectorX pumaReady() {
  VectorX q(6);
  q << 0.2, 0.6, -2.2, 0.3, 0.7, 0.1;
  return q;
}

/// The PUMA's self pairs that are always within a few centimetres of each other (the wrist
/// primitives link3–link5, link3–link6, link4–link6 overlap by design; the shoulder cylinder of
/// link2 stays 8 cm above the base): disabled, as a world file would.
inline CollisionOptions pumaSelfExclusions() {
  CollisionOptions o;
  o.fuseCapsules = false;
  o.disabledLinkPairs = {
      {"link3", "link5"}, {"link3", "link6"}, {"link4", "link6"}, {"base_link", "link2"}};
  return o;
}

/// A robot, its collision world and the data of the three avoidance stages.
struct FieldWorld {
  Model model;
  CollisionModel world;

  /// The tests name the URDF's own primitives (link4_collision_1 is the wrist sphere): no fusing.
  static CollisionOptions unfused() {
    CollisionOptions o;
    o.fuseCapsules = false;
    return o;
  }
  explicit FieldWorld(const CollisionOptions& options = unfused())
      : model(loadUrdf(kPumaUrdf)), world(loadCollisionModel(model, kPumaUrdf, options)) {}
  FieldWorld(Model m, CollisionModel w) : model(std::move(m)), world(std::move(w)) {}

  /// World placement of link geometry `name` at q.
  SE3 geometryPose(const std::string& name, const VectorX& q) const {
    Data d(model);
    computeJointJacobians(model, d, q);
    for (const LinkGeometry& g : world.geometries)
      if (g.name == name) return d.oMi[g.body] * g.placement;
    throw std::invalid_argument("no geometry " + name);
  }
};

/// The per-tick state of the avoidance stages: made once after the world is complete.
struct FieldStep {
  const FieldWorld& w;
  Data data;
  CollisionData cdata;
  FieldData fields;

  explicit FieldStep(const FieldWorld& world)
      : w(world), data(world.model), cdata(world.world), fields(world.model, world.world) {}

  /// Kinematics, proximity within the options' range at time t, fields.
  FieldResult run(const FieldOptions& options, const VectorX& q, const VectorX& v, double t = 0.0,
                  const MatrixX* Minv = nullptr) {
    computeJointJacobians(w.model, data, q);
    computeProximity(w.world, cdata, data, proximityRange(options), t);
    return computeFields(w.model, data, w.world, cdata, options, fields, q, v, Minv);
  }
  /// Σ U at q (time t).
  double energy(const FieldOptions& options, const VectorX& q, double t = 0.0) {
    run(options, q, VectorX::Zero(w.model.nv), t);
    return fields.status.energy;
  }
};

/// −∂U/∂q by central differences with step h [rad].
inline VectorX minusEnergyGradient(FieldStep& step, const FieldOptions& options, const VectorX& q,
                                   double h, double t = 0.0) {
  VectorX g(q.size());
  for (int i = 0; i < q.size(); ++i) {
    VectorX qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    g[i] = -(step.energy(options, qp, t) - step.energy(options, qm, t)) / (2.0 * h);
  }
  return g;
}

}  // namespace cosmos::test
