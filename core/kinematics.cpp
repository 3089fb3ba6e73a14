#include "core/kinematics.hpp"

#include <cassert>

#include "core/joint.hpp"

namespace cosmos {

namespace {
enum class Level { Position, Velocity, Acceleration };

// q = nullptr keeps the placements data.liMi and data.oMi already in data.
template <Level L>
void kinematicsPass(const Model& model, Data& data, const VectorX* q, const VectorX* v,
                    const VectorX* a) {
  assert(check(model, data) && (q == nullptr || q->size() == model.nq) &&
         (v == nullptr || v->size() == model.nv) && (a == nullptr || a->size() == model.nv));
  data.oMi[0] = SE3{};
  data.v[0].setZero();
  data.a[0].setZero();
  for (int i = 1; i < model.nbodies; ++i) {
    const int lambda = model.parent[i];
    if (q != nullptr) {
      data.liMi[i] = placementInParent(model, i, *q);
      data.oMi[i] = data.oMi[lambda] * data.liMi[i];
    }
    if constexpr (L == Level::Position) continue;
    const Motion vJ = jointMotion(model, i, *v);  // S q̇
    data.v[i] = data.liMi[i].actInvMotion(data.v[lambda]) + vJ;
    if constexpr (L == Level::Acceleration) {
      // S q̈ + v × S q̇ (S is constant in the body frame)
      data.a[i] = data.liMi[i].actInvMotion(data.a[lambda]) + jointMotion(model, i, *a) +
                  crossMotion(data.v[i], vJ);
    }
  }
}
}  // namespace

void forwardKinematics(const Model& model, Data& data, const VectorX& q) {
  kinematicsPass<Level::Position>(model, data, &q, nullptr, nullptr);
}

void forwardKinematics(const Model& model, Data& data, const VectorX& q, const VectorX& v) {
  kinematicsPass<Level::Velocity>(model, data, &q, &v, nullptr);
}

void forwardKinematics(const Model& model, Data& data, const VectorX& q, const VectorX& v,
                       const VectorX& a) {
  kinematicsPass<Level::Acceleration>(model, data, &q, &v, &a);
}

void forwardMotion(const Model& model, Data& data, const VectorX& v, const VectorX& a) {
  kinematicsPass<Level::Acceleration>(model, data, nullptr, &v, &a);
}

SE3 framePlacement(const Model& model, const Data& data, int frame) {
  const Frame& F = model.frames[frame];
  return data.oMi[F.body] * F.placement;
}

void updateFramePlacements(const Model& model, Data& data) {
  for (std::size_t k = 0; k < model.frames.size(); ++k) {
    data.oMf[k] = framePlacement(model, data, static_cast<int>(k));
  }
}

}  // namespace cosmos
