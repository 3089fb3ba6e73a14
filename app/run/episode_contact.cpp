// Contact and force control of an episode (worlds/SCHEMA.md "Contact and force control"): the
// plant's contact candidates from the true state at every plant step, whether a proximity is a
// force goal's intended contact, and the law's force rows at a servo tick, khatib (17-19).

#include "app/run/episode_state.hpp"

#include <span>

#include "core/controller_khatib.hpp"
#include "core/kinematics.hpp"

namespace cosmos {

// The contact candidates of the next plant step from the true state (truthData at plant.q()):
// every link–solid-obstacle pair within kContactRange, its point on the link in the body frame,
// and the sensor frames' origins there. Allocates nothing.
void Episode::State::updateContacts(double t) {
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
// has left the contact range (kContactRange) of the solid obstacles after one. It is neither a
// collision nor a clearance.
bool Episode::State::intendedContact(const Proximity& p) const {
  return (forceActive != nullptr || handNear) && p.obstacle >= 0 &&
         solidObstacle[static_cast<std::size_t>(p.obstacle)] != 0 && p.body >= handBegin &&
         p.body < handEnd;
}

// The force rows at a servo tick (khatib (17-19)): on a new goal the selection and gains of its
// force reference (or none), then F_d from its profile and F_s from the first sensor; the force
// error (noise-free force, from `settle` after the first touch) and the contact losses.
void Episode::State::updateForce(double t, bool goalMode) {
  const bool goalActive = goalMode && activeGoal < static_cast<int>(goals.size());
  const ForceGoalSpec* f = goalActive && currentGoal().force ? &*currentGoal().force : nullptr;
  if (f != forceActive) {
    forceActive = f;
    forceSelection.setOnes();
    if (f != nullptr) forceSelection.head<3>() = Vector3::Ones() - f->axes;
    forceFrame = f != nullptr ? f->frame : Matrix3::Identity();
    khatib->setForceTask(forceSelection, forceFrame, f != nullptr ? f->gain : 0.0,
                         f != nullptr ? f->damping : KhatibOptions{}.forceDamping);
    khatib->setAttractor(f == nullptr);
    forceStart = t;
    touched = false;
    forceReferenceRows.setZero();
    forceSensedRows.setZero();
    forceTarget.setZero();
  }
  const bool now = sensors.front().trueWrench().head<3>().squaredNorm() > 0.0;
  // The hand within the contact range of a solid obstacle (a contact candidate on it): a peg
  // resting in its hole touches no wall, yet has not left it.
  bool near = now;
  for (int k = 0; k < contactCount; ++k) {
    const int body = contacts[static_cast<std::size_t>(k)].body;
    near = near || (body >= handBegin && body < handEnd);
  }
  if (f == nullptr) {
    khatib->setForce(forceReferenceRows, forceSensedRows);
    handNear = handNear && near;  // leaving the surface after a force goal
    return;
  }
  handNear = true;
  if (now && !touched) {
    touched = true;
    touchTime = t;
    if (f->contactNormal) {
      // S from the contact normal at the first touch: the rotation taking z onto the mean normal
      // of the hand's penetrating pairs (weighted by depth), Ω = Sᵀ Σ S (khatib (17)).
      Vector3 n = Vector3::Zero();
      for (int k = 0; k < contactData->count; ++k) {
        const Proximity& p = contactData->proximities[static_cast<std::size_t>(k)];
        if (p.distance < 0.0 && p.body >= handBegin && p.body < handEnd) n -= p.distance * p.normal;
      }
      if (n.squaredNorm() > 0.0) {
        forceFrame =
            Eigen::Quaterniond::FromTwoVectors(Vector3::UnitZ(), n).toRotationMatrix().transpose();
        khatib->setForceTask(forceSelection, forceFrame, f->gain, f->damping);
      }
    }
  }
  forceTarget = forceFrame.transpose() * forceReference(*f, t - forceStart);  // world
  forceReferenceRows.head<3>() = forceTarget;
  forceSensedRows.head<3>() = sensors.front().wrench().head<3>();
  khatib->setForce(forceReferenceRows, forceSensedRows);
  const Vector3 sensed = sensors.front().trueWrench().head<3>();
  if (touched && touching && !now) ++contactLost;
  touching = now;
  if (touched && t >= touchTime + f->settle - 1e-12) {
    forceSquaredError += f->axes.cwiseProduct(forceFrame * (forceTarget - sensed)).squaredNorm();
    ++forceSamples;
  }
}

}  // namespace cosmos
