// What the collision tests share: poses, temporary files, the message of a LoadError, and the
// meshes the tests and benchmarks build (so that both measure the same shapes).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "collision/mesh.hpp"
#include "core/error.hpp"
#include "core/spatial.hpp"

namespace cosmos::test {

inline SE3 at(double x, double y, double z) { return {Matrix3::Identity(), Vector3(x, y, z)}; }

/// A rotation by `angle` about `axis`, then a translation to p.
inline SE3 rotated(const Vector3& axis, double angle, const Vector3& p) {
  return {Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(), p};
}

/// A path in GoogleTest's temporary folder.
inline std::string tempPath(const std::string& name) { return testing::TempDir() + name; }

/// The message of the LoadError f throws, or "no LoadError".
inline std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const LoadError& e) {
    return e.what();
  }
  return "no LoadError";
}

/// Icosahedron subdivided `levels` times, vertices on the sphere of radius r, outward triangles.
inline TriangleMesh icosphere(double r, int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh m;
  m.name = "icosphere";
  for (const Vector3& v :
       {Vector3(-1, t, 0), Vector3(1, t, 0), Vector3(-1, -t, 0), Vector3(1, -t, 0),
        Vector3(0, -1, t), Vector3(0, 1, t), Vector3(0, -1, -t), Vector3(0, 1, -t),
        Vector3(t, 0, -1), Vector3(t, 0, 1), Vector3(-t, 0, -1), Vector3(-t, 0, 1)})
    m.vertices.push_back(r * v.normalized());
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    const auto middle = [&](int a, int b) {
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      m.vertices.push_back(r * (m.vertices[a] + m.vertices[b]).normalized());
      return midpoint[key] = static_cast<int>(m.vertices.size()) - 1;
    };
    std::vector<std::array<int, 3>> finer;
    for (const auto& [a, b, c] : m.triangles) {
      const int ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
      finer.insert(finer.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
    }
    m.triangles = finer;
  }
  // Outward: the sphere is centred on the origin.
  for (auto& tri : m.triangles) {
    const Vector3& a = m.vertices[tri[0]];
    if ((m.vertices[tri[1]] - a).cross(m.vertices[tri[2]] - a).dot(a) < 0.0)
      std::swap(tri[1], tri[2]);
  }
  return m;
}

}  // namespace cosmos::test
