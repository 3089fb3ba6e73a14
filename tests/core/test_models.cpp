#include "test_models.hpp"

#include <algorithm>
#include <cmath>

#include "core/urdf.hpp"

namespace cosmos::test {

Model loadRobot(const std::string& file) {
  return loadUrdf(std::string(COSMOS_ROBOTS_DIR) + "/" + file);
}

std::vector<NamedModel> bundledRobots() {
  std::vector<NamedModel> robots;
  for (const char* stem : {"puma560", "panda", "panda_hand", "planar3", "space_robot"}) {
    const std::string file = std::string(stem) + ".urdf";
    robots.push_back({stem, [file] { return loadRobot(file); }});
  }
  return robots;
}

namespace {
// Every draw is a statement of its own: the order of a call's arguments is unspecified, and clang
// and GCC made different models of one seed. The draws keep the order GCC gave them (last argument
// first), so the models are those the tests were written with.
double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
Vector3 uniform3(std::mt19937& rng, double lo, double hi) {
  const double z = uniform(rng, lo, hi), y = uniform(rng, lo, hi), x = uniform(rng, lo, hi);
  return {x, y, z};
}
Eigen::Vector4d normal4(std::mt19937& rng) {
  std::normal_distribution<double> n;
  const double d = n(rng), c = n(rng), b = n(rng), a = n(rng);
  return {a, b, c, d};
}
Vector3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n;
  const double z = n(rng), y = n(rng), x = n(rng);
  return Vector3(x, y, z).normalized();
}
Matrix3 randomRotation(std::mt19937& rng) {
  const Eigen::Vector4d wxyz = normal4(rng);
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).normalized().toRotationMatrix();
}
// A solid box of random size and mass, rotated and offset: always a physical rigid body.
Inertia randomInertia(std::mt19937& rng) {
  const double m = uniform(rng, 0.2, 5.0);
  const Vector3 s = uniform3(rng, 0.02, 0.4);
  const Vector3 d(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(),
                  s.x() * s.x() + s.y() * s.y());
  const Matrix3 R = randomRotation(rng);
  const Matrix3 Ic = R * (m / 12.0 * d).asDiagonal() * R.transpose();
  const Vector3 c = uniform3(rng, -0.2, 0.2);
  return Inertia::fromMassComInertia(m, c, Ic);
}
}  // namespace

namespace {
// A random revolute (or, one time in four, prismatic) joint and body on `parent`.
void addRandomBody(Model& model, std::mt19937& rng, int parent) {
  const Matrix3 R = randomRotation(rng);
  const SE3 X{R, uniform3(rng, -0.5, 0.5)};
  const bool prismatic = uniform(rng, 0, 1) < 0.25;
  JointLimits limits;
  limits.lower = prismatic ? -0.5 : -2.5;
  limits.upper = prismatic ? 0.5 : 2.5;
  const std::string n = std::to_string(model.nbodies);
  const Inertia inertia = randomInertia(rng);
  model.addBody(parent, prismatic ? JointType::Prismatic : JointType::Revolute, randomUnit(rng), X,
                inertia, "link" + n, "joint" + n, limits);
}

void addFrames(Model& model, std::mt19937& rng) {
  for (int i = 0; i < model.nbodies; ++i) model.addFrame(model.bodyName[i], i, SE3{});
  model.addFrame("tool", model.nbodies - 1, SE3{randomRotation(rng), Vector3(0.1, -0.05, 0.2)});
}
}  // namespace

Model randomTree(std::mt19937& rng, int bodies, bool floatingBase) {
  Model model;
  model.name = "random_tree";
  if (floatingBase) {
    model.addBody(0, JointType::Floating, Vector3::Zero(), SE3{}, randomInertia(rng), "base",
                  "root_joint");
  }
  while (model.nbodies - 1 < bodies + (floatingBase ? 1 : 0)) {
    // The parent is the last body or one of its ancestors (depth-first order).
    std::vector<int> path;
    for (int a = model.nbodies - 1; a >= 0; a = model.parent[a]) path.push_back(a);
    if (floatingBase) path.pop_back();  // keep the floating base the only child of the root
    // Mostly the last body or its parent or grandparent: deep trees with some branches.
    const std::size_t pick = std::uniform_int_distribution<std::size_t>(
        0, std::min<std::size_t>(path.size(), 3) - 1)(rng);
    addRandomBody(model, rng, path[pick]);
  }
  addFrames(model, rng);
  return model;
}

Model randomArms(std::mt19937& rng, int arms, int bodiesPerArm, bool floatingBase) {
  Model model;
  model.name = "random_arms";
  const int root = floatingBase ? 1 : 0;
  if (floatingBase) {
    model.addBody(0, JointType::Floating, Vector3::Zero(), SE3{}, randomInertia(rng), "base",
                  "root_joint");
  }
  for (int a = 0; a < arms; ++a) {
    for (int k = 0; k < bodiesPerArm; ++k)
      addRandomBody(model, rng, k == 0 ? root : model.nbodies - 1);
  }
  addFrames(model, rng);
  return model;
}

VectorX randomConfiguration(const Model& model, std::mt19937& rng) {
  VectorX q(model.nq);
  for (int k = 0; k < model.nq; ++k) {
    const double lo = std::isfinite(model.lowerPosition[k]) ? model.lowerPosition[k] : -M_PI;
    const double hi = std::isfinite(model.upperPosition[k]) ? model.upperPosition[k] : M_PI;
    q[k] = uniform(rng, lo, hi);
  }
  if (model.hasFloatingBase()) {
    const int iq = model.idxQ[1];
    q.segment<4>(iq + 3) = normal4(rng).normalized();
  }
  return q;
}

VectorX randomVector(int n, std::mt19937& rng, double scale) {
  VectorX v(n);
  for (int k = 0; k < n; ++k) v[k] = uniform(rng, -scale, scale);
  return v;
}

}  // namespace cosmos::test
