// Spatial algebra on fixed-size types (Featherstone, "Rigid Body Dynamics Algorithms", 2008, ch.
// 2).
//
// Spatial motion and force vectors are 6-vectors ordered [linear; angular] (DESIGN.md conventions).
// A motion vector m = [v; ω] expressed in frame A at A's origin; a force vector f = [f; n]
// likewise. SE3 X_AB is the pose of frame B in frame A: a point p_B maps to p_A = R p_B + p.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cosmos {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Matrix3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;
using VectorX = Eigen::VectorXd;
using MatrixX = Eigen::MatrixXd;
using Motion = Vector6;  ///< [v; ω], [m/s; rad/s]
using Force = Vector6;   ///< [f; n], [N; N·m]

/// [a]× such that [a]× b = a × b.
inline Matrix3 skew(const Vector3& a) {
  Matrix3 S;
  S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return S;
}

/// Rigid transform X_AB = (R, p): orientation and origin of B expressed in A.
struct SE3 {
  Matrix3 R = Matrix3::Identity();
  Vector3 p = Vector3::Zero();

  SE3 operator*(const SE3& B) const { return {R * B.R, R * B.p + p}; }
  SE3 inverse() const { return {R.transpose(), -(R.transpose() * p)}; }

  /// p_A = R p_B + p.
  Vector3 actPoint(const Vector3& pB) const { return R * pB + p; }
  /// p_B = Rᵀ (p_A − p).
  Vector3 actInvPoint(const Vector3& pA) const { return R.transpose() * (pA - p); }

  /// Motion expressed in B → in A (Featherstone (2.24): ω' = R ω, v' = R v + p × R ω).
  template <typename D>
  Motion actMotion(const Eigen::MatrixBase<D>& m) const {
    Motion r;
    r.tail<3>().noalias() = R * m.template tail<3>();
    r.head<3>().noalias() = R * m.template head<3>();
    r.head<3>() += p.cross(r.tail<3>());
    return r;
  }
  /// Motion expressed in A → in B.
  template <typename D>
  Motion actInvMotion(const Eigen::MatrixBase<D>& m) const {
    Motion r;
    r.tail<3>().noalias() = R.transpose() * m.template tail<3>();
    const Vector3 v = m.template head<3>() - p.cross(m.template tail<3>());
    r.head<3>().noalias() = R.transpose() * v;
    return r;
  }
  /// Force expressed in B → in A (f' = R f, n' = R n + p × R f).
  template <typename D>
  Force actForce(const Eigen::MatrixBase<D>& f) const {
    Force r;
    r.head<3>().noalias() = R * f.template head<3>();
    r.tail<3>().noalias() = R * f.template tail<3>();
    r.tail<3>() += p.cross(r.head<3>());
    return r;
  }
  /// Force expressed in A → in B.
  template <typename D>
  Force actInvForce(const Eigen::MatrixBase<D>& f) const {
    Force r;
    r.head<3>().noalias() = R.transpose() * f.template head<3>();
    const Vector3 n = f.template tail<3>() - p.cross(f.template head<3>());
    r.tail<3>().noalias() = R.transpose() * n;
    return r;
  }
  /// The 6×6 motion transform of actMotion.
  Matrix6 motionMatrix() const {
    Matrix6 X;
    X.topLeftCorner<3, 3>() = R;
    X.topRightCorner<3, 3>() = skew(p) * R;
    X.bottomLeftCorner<3, 3>().setZero();
    X.bottomRightCorner<3, 3>() = R;
    return X;
  }
};

/// Spatial cross product for motions, m1 × m2 (Featherstone (2.31)).
template <typename D1, typename D2>
Motion crossMotion(const Eigen::MatrixBase<D1>& m1, const Eigen::MatrixBase<D2>& m2) {
  Motion r;
  const auto v1 = m1.template head<3>();
  const auto w1 = m1.template tail<3>();
  r.head<3>() = w1.cross(m2.template head<3>()) + v1.cross(m2.template tail<3>());
  r.tail<3>() = w1.cross(m2.template tail<3>());
  return r;
}

/// Spatial cross product of a motion with a force, m ×* f (Featherstone (2.32)).
template <typename D1, typename D2>
Force crossForce(const Eigen::MatrixBase<D1>& m, const Eigen::MatrixBase<D2>& f) {
  Force r;
  const auto v = m.template head<3>();
  const auto w = m.template tail<3>();
  r.head<3>() = w.cross(f.template head<3>());
  r.tail<3>() = w.cross(f.template tail<3>()) + v.cross(f.template head<3>());
  return r;
}

/// Spatial inertia of a rigid body about a frame's origin, stored as mass m [kg], first moment
/// h = m c [kg·m] and rotational inertia Ī about the origin [kg·m²]. This form needs no division
/// by m, so massless bodies (the published PUMA 560 link 1) are exact.
struct Inertia {
  double m = 0.0;
  Vector3 h = Vector3::Zero();
  Matrix3 I = Matrix3::Zero();

  /// From mass, centre of mass c and inertia I_c about the centre of mass (parallel-axis theorem:
  /// Ī = I_c + m (cᵀc E − c cᵀ)).
  static Inertia fromMassComInertia(double mass, const Vector3& c, const Matrix3& Ic) {
    Inertia Y;
    Y.m = mass;
    Y.h = mass * c;
    Y.I = Ic + mass * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose());
    return Y;
  }

  /// f = Y m: [m v − h × ω; Ī ω + h × v] (Featherstone (2.63) in [linear; angular] order).
  template <typename D>
  Force operator*(const Eigen::MatrixBase<D>& v) const {
    Force f;
    const auto lin = v.template head<3>();
    const auto ang = v.template tail<3>();
    f.head<3>() = m * lin - h.cross(ang);
    f.tail<3>().noalias() = I * ang;
    f.tail<3>() += h.cross(lin);
    return f;
  }

  Inertia& operator+=(const Inertia& o) {
    m += o.m;
    h += o.h;
    I += o.I;
    return *this;
  }

  /// The same body's inertia expressed in A, when this one is expressed in B and X = X_AB:
  /// h' = R h + m p, Ī' = R Ī Rᵀ − ([Rh]×[p]× + [p]×[Rh]× + m [p]×[p]×).
  Inertia expressedIn(const SE3& X) const {
    Inertia Y;
    Y.m = m;
    const Vector3 Rh = X.R * h;
    Y.h = Rh + m * X.p;
    const double hp = Rh.dot(X.p);
    Matrix3 cross = X.p * Rh.transpose() + Rh * X.p.transpose();
    cross.diagonal().array() -= 2.0 * hp;  // [a]×[b]× + [b]×[a]× = b aᵀ + a bᵀ − 2 (a·b) E
    Matrix3 pp = X.p * X.p.transpose();
    pp.diagonal().array() -= X.p.squaredNorm();  // [p]×[p]× = p pᵀ − |p|² E
    Y.I.noalias() = X.R * I * X.R.transpose();
    Y.I -= cross + m * pp;
    return Y;
  }

  /// [[m E, −[h]×], [[h]×, Ī]].
  Matrix6 matrix() const {
    Matrix6 M;
    M.topLeftCorner<3, 3>() = m * Matrix3::Identity();
    M.topRightCorner<3, 3>() = -skew(h);
    M.bottomLeftCorner<3, 3>() = skew(h);
    M.bottomRightCorner<3, 3>() = I;
    return M;
  }
};

/// Articulated-body inertia (a general symmetric 6×6) expressed in A, given it in B and X = X_AB:
/// I_A = X* I_B X⁻¹ (Featherstone (2.66)), computed on 3×3 blocks.
inline Matrix6 expressInertiaMatrixIn(const SE3& X, const Matrix6& IB) {
  // Rotate: A = diag(R, R) I diag(Rᵀ, Rᵀ).
  Matrix6 A;
  const Matrix3& R = X.R;
  A.topLeftCorner<3, 3>().noalias() = R * IB.topLeftCorner<3, 3>() * R.transpose();
  A.topRightCorner<3, 3>().noalias() = R * IB.topRightCorner<3, 3>() * R.transpose();
  A.bottomRightCorner<3, 3>().noalias() = R * IB.bottomRightCorner<3, 3>() * R.transpose();
  A.bottomLeftCorner<3, 3>() = A.topRightCorner<3, 3>().transpose();
  // Translate by p: with P = [p]×, I_A = [[A11, A12 − A11 P], [P A11 + A21, P(A12 − A11 P) + A22 −
  // A21 P]].
  const Matrix3 P = skew(X.p);
  const Matrix3 B12 = A.topRightCorner<3, 3>() - A.topLeftCorner<3, 3>() * P;
  Matrix6 out;
  out.topLeftCorner<3, 3>() = A.topLeftCorner<3, 3>();
  out.topRightCorner<3, 3>() = B12;
  out.bottomLeftCorner<3, 3>() = B12.transpose();
  out.bottomRightCorner<3, 3>().noalias() =
      P * B12 + A.bottomRightCorner<3, 3>() - A.bottomLeftCorner<3, 3>() * P;
  return out;
}

/// Rotation exp([ω]×) by Rodrigues' formula, with a Taylor expansion near zero.
Matrix3 exp3(const Vector3& w);
/// SE3 exponential of a twist [v; ω] expressed in the moving frame (Murray, Li & Sastry (2.36)).
SE3 exp6(const Motion& nu);
/// Rotation from a unit axis and an angle [rad] (Rodrigues).
Matrix3 axisAngle(const Vector3& unitAxis, double angle);

}  // namespace cosmos
