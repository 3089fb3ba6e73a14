// Exponential maps on SO(3) and SE(3) (Murray, Li & Sastry, "A Mathematical Introduction to Robotic
// Manipulation", 1994, (2.14, 2.36)).
#include "core/spatial.hpp"

#include <cmath>

namespace cosmos {

Matrix3 axisAngle(const Vector3& unitAxis, double angle) {
  // R = E + sin θ [a]× + (1 − cos θ) [a]×²
  const double s = std::sin(angle);
  const double c = std::cos(angle);
  const double t = 1.0 - c;
  const double x = unitAxis.x(), y = unitAxis.y(), z = unitAxis.z();
  Matrix3 R;
  R << c + t * x * x, t * x * y - s * z, t * x * z + s * y,  //
      t * x * y + s * z, c + t * y * y, t * y * z - s * x,   //
      t * x * z - s * y, t * y * z + s * x, c + t * z * z;
  return R;
}

namespace {
// Coefficients a = sin θ / θ, b = (1 − cos θ) / θ², c = (θ − sin θ) / θ³, with Taylor series for
// small θ where the closed forms lose precision.
struct ExpCoefficients {
  double a, b, c;
};
ExpCoefficients expCoefficients(double theta) {
  const double t2 = theta * theta;
  if (t2 < 1e-6) {
    return {1.0 - t2 / 6.0 + t2 * t2 / 120.0, 0.5 - t2 / 24.0 + t2 * t2 / 720.0,
            1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0};
  }
  const double s = std::sin(theta);
  return {s / theta, (1.0 - std::cos(theta)) / t2, (theta - s) / (t2 * theta)};
}
}  // namespace

Matrix3 exp3(const Vector3& w) {
  const ExpCoefficients k = expCoefficients(w.norm());
  const Matrix3 W = skew(w);
  return Matrix3::Identity() + k.a * W + k.b * W * W;
}

SE3 exp6(const Motion& nu) {
  const Vector3 w = nu.tail<3>();
  const ExpCoefficients k = expCoefficients(w.norm());
  const Matrix3 W = skew(w);
  const Matrix3 W2 = W * W;
  SE3 X;
  X.R = Matrix3::Identity() + k.a * W + k.b * W2;
  // p = (E + b [ω]× + c [ω]×²) v
  X.p = (Matrix3::Identity() + k.b * W + k.c * W2) * nu.head<3>();
  return X;
}

}  // namespace cosmos
