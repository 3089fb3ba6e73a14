#include "core/model.hpp"

#include <stdexcept>

namespace cosmos {

namespace {
void appendEntries(VectorX& v, int count, double value) {
  const Eigen::Index n = v.size();
  v.conservativeResize(n + count);
  v.tail(count).setConstant(value);
}
}  // namespace

int Model::addBody(int parentBody, JointType type, const Vector3& unitAxis, const SE3& placement,
                   const Inertia& bodyInertia, const std::string& body, const std::string& joint,
                   const JointLimits& limits) {
  const int last = nbodies - 1;
  bool onPath = false;  // depth-first order: the parent must be the last body or an ancestor of it
  for (int a = last; a >= 0 && !onPath; a = parent[a]) onPath = a == parentBody;
  if (parentBody < 0 || !onPath) {
    throw std::invalid_argument("Model::addBody: body '" + body +
                                "' breaks the depth-first order (its parent must be the last body "
                                "added or one of its ancestors)");
  }
  if (type == JointType::Floating && parentBody != 0) {
    throw std::invalid_argument("Model::addBody: floating joint '" + joint +
                                "' must attach to the root body");
  }
  const int i = nbodies++;
  const int jq = type == JointType::Floating ? 7 : 1;
  const int jv = type == JointType::Floating ? 6 : 1;
  parent.push_back(parentBody);
  subtreeEnd.push_back(i + 1);
  for (int a = parentBody; a >= 0; a = parent[a]) subtreeEnd[a] = i + 1;
  jointType.push_back(type);
  axis.push_back(type == JointType::Floating ? Vector3::Zero() : unitAxis);
  jointPlacement.push_back(placement);
  inertia.push_back(bodyInertia);
  idxQ.push_back(nq);
  idxV.push_back(nv);
  nqJoint.push_back(jq);
  nvJoint.push_back(jv);
  bodyName.push_back(body);
  jointName.push_back(joint);
  for (int k = 0; k < jv; ++k) {
    Motion S = Motion::Zero();
    if (type == JointType::Revolute) S.tail<3>() = unitAxis;
    if (type == JointType::Prismatic) S.head<3>() = unitAxis;
    if (type == JointType::Floating) S[k] = 1.0;
    motionSubspace.push_back(S);
    bodyOfDof.push_back(i);
  }
  nq += jq;
  nv += jv;
  const double inf = std::numeric_limits<double>::infinity();
  appendEntries(lowerPosition, jq, type == JointType::Floating ? -inf : limits.lower);
  appendEntries(upperPosition, jq, type == JointType::Floating ? inf : limits.upper);
  appendEntries(velocityLimit, jv, type == JointType::Floating ? inf : limits.velocity);
  appendEntries(effortLimit, jv, type == JointType::Floating ? inf : limits.effort);
  appendEntries(armature, jv, 0.0);
  return i;
}

int Model::addFrame(const std::string& frameName, int body, const SE3& placement) {
  frames.push_back({frameName, body, placement});
  return static_cast<int>(frames.size()) - 1;
}

void Model::appendInertia(int body, const Inertia& extra) { inertia[body] += extra; }

int Model::frameIndex(const std::string& frameName) const {
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (frames[k].name == frameName) return static_cast<int>(k);
  }
  return -1;
}

VectorX Model::neutralConfiguration() const {
  VectorX q = VectorX::Zero(nq);
  if (hasFloatingBase()) q[idxQ[1] + 3] = 1.0;  // qw
  return q;
}

void integrate(const Model& model, const VectorX& q, const VectorX& v, VectorX& qOut) {
  qOut.resize(model.nq);
  for (int i = 1; i < model.nbodies; ++i) {
    const int iq = model.idxQ[i];
    const int iv = model.idxV[i];
    if (model.jointType[i] != JointType::Floating) {
      qOut[iq] = q[iq] + v[iv];
      continue;
    }
    const Eigen::Quaterniond quat(q[iq + 3], q[iq + 4], q[iq + 5], q[iq + 6]);
    SE3 X{quat.normalized().toRotationMatrix(), q.segment<3>(iq)};
    X = X * exp6(v.segment<6>(iv));
    Eigen::Quaterniond out(X.R);
    if (out.dot(quat) < 0) out.coeffs() = -out.coeffs();  // stay on the same hemisphere as q
    qOut.segment<3>(iq) = X.p;
    qOut.segment<4>(iq + 3) << out.w(), out.x(), out.y(), out.z();
  }
}

}  // namespace cosmos
