// The inverse-dynamics regressor: τ = Y(q, q̇, q̈) θ, linear in the inertial parameters of every body
// and in the joint friction and rotor-inertia parameters (An, Atkeson & Hollerbach 1988; the
// parameter vector of nakanishi (80)).
//
// Body i contributes ten columns, θ_i = [m, m c_x, m c_y, m c_z, Ixx, Ixy, Ixz, Iyy, Iyz, Izz]:
// mass [kg], first moment h = m c [kg·m] and the rotational inertia Ī about the body frame's origin
// (the joint frame) [kg·m²], all in body axes — the Inertia type's (m, h, Ī). Then, per DOF of
// every joint that is not a floating base, the optional columns: viscous friction d (τ_f = d q̇),
// Coulomb friction (τ_f = f_c sign q̇) and armature (rotor inertia reflected to the joint, τ = a q̈).
#pragma once

#include <vector>

#include "core/data.hpp"

namespace cosmos {

/// The ten inertial parameters of one body.
using InertialParameters = Eigen::Matrix<double, 10, 1>;

/// Which joint columns the regressor has beyond the ten inertial columns per body.
struct RegressorOptions {
  bool viscous = true;    ///< d [N·m·s/rad] per joint DOF (nakanishi (80))
  bool coulomb = false;   ///< f_c [N·m] per joint DOF
  bool armature = false;  ///< rotor inertia [kg·m²] per joint DOF
};

/// Where each parameter sits in θ: body i's ten at inertial(i), then one block per enabled joint
/// column kind with an entry for every actuated DOF (every DOF that is not a floating base's).
struct RegressorLayout {
  RegressorOptions options;
  int bodies = 0;              ///< moving bodies (Model::nbodies − 1)
  std::vector<int> jointDofs;  ///< the DOFs that get joint columns, ascending
  std::vector<int> dofColumn;  ///< per DOF: its index in jointDofs, or −1
  int columns = 0;             ///< size of θ

  int inertial(int body) const { return 10 * (body - 1); }
  /// Column of DOF k's viscous / Coulomb / armature parameter, or −1 when not in the layout.
  int viscous(int k) const { return joint(k, options.viscous, 0); }
  int coulomb(int k) const { return joint(k, options.coulomb, options.viscous); }
  int armature(int k) const {
    return joint(k, options.armature, options.viscous + options.coulomb);
  }

 private:
  int joint(int k, bool enabled, int block) const {
    if (!enabled || dofColumn[k] < 0) return -1;
    return 10 * bodies + block * static_cast<int>(jointDofs.size()) + dofColumn[k];
  }
};

RegressorLayout makeRegressorLayout(const Model& model, const RegressorOptions& options);

/// θ_i of an inertia: [m, h, Ixx, Ixy, Ixz, Iyy, Iyz, Izz] of Ī about the body origin.
InertialParameters inertialParameters(const Inertia& Y);
/// The inertia of θ_i (no check: an identified θ_i may be physically inconsistent).
Inertia inertiaOfParameters(const InertialParameters& theta);

/// θ of a model: its body inertias and armature, with the given friction (size nv each, empty =
/// zero).
VectorX modelParameters(const Model& model, const RegressorLayout& layout,
                        const VectorX& viscous = {}, const VectorX& coulomb = {});
/// A copy of `model` with the body inertias (and armature, when in the layout) of θ.
Model modelWithParameters(const Model& model, const RegressorLayout& layout, const VectorX& theta);

/// Y(q, q̇, q̈) such that τ = Y θ equals rnea(q, q̇, q̈) plus the friction terms, written into Y
/// (nv × layout.columns, sized by the caller; entries the structure makes zero are written too).
/// Uses data.liMi, data.v and data.aGravity as scratch; allocates nothing.
void computeRegressor(const Model& model, Data& data, const RegressorLayout& layout,
                      const VectorX& q, const VectorX& v, const VectorX& a, MatrixX& Y);

}  // namespace cosmos
