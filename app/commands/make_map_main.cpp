// cosmos-make-map SCENE OUTPUT: rasterizes a scene of primitives (format in worlds/maps/room.scene)
// into an OctoMap occupancy map, .bt or .ot, written atomically. Exit codes: 0 written, 2 bad
// input (the message names the file, the line and what was expected).
#include <Eigen/Geometry>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "collision/occupancy_map.hpp"
#include "core/error.hpp"

namespace {

using namespace cosmos;

struct Scene {
  double resolution = 0.0;
  std::vector<MapPrimitive> primitives;
};

/// Reads `count` numbers, then optionally three more (roll pitch yaw); anything else is an error.
std::vector<double> numbers(std::istringstream& in, int count, bool rotation,
                            const std::string& file, int line, const std::string& keyword,
                            const std::string& usage) {
  std::vector<double> values;
  for (double v; in >> v;) values.push_back(v);
  const bool complete = static_cast<int>(values.size()) == count ||
                        (rotation && static_cast<int>(values.size()) == count + 3);
  if (!in.eof() || !complete)
    throw LoadError(file, line, keyword, "expected '" + usage + "'",
                    "lengths in metres and angles in radians, separated by spaces");
  if (rotation && static_cast<int>(values.size()) == count) values.insert(values.end(), 3, 0.0);
  return values;
}

SE3 pose(const std::vector<double>& v, std::size_t at) {
  // URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
  const Matrix3 R = (Eigen::AngleAxisd(v[at + 5], Vector3::UnitZ()) *
                     Eigen::AngleAxisd(v[at + 4], Vector3::UnitY()) *
                     Eigen::AngleAxisd(v[at + 3], Vector3::UnitX()))
                        .toRotationMatrix();
  return {R, Vector3(v[at], v[at + 1], v[at + 2])};
}

Scene readScene(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw LoadError(file, 0, "scene", "cannot open the file", "check the path");
  Scene scene;
  int line = 0;
  for (std::string text; std::getline(in, text);) {
    ++line;
    const std::string content = text.substr(0, text.find('#'));
    std::istringstream words(content);
    std::string keyword;
    if (!(words >> keyword)) continue;
    if (keyword == "resolution") {
      scene.resolution = numbers(words, 1, false, file, line, keyword, "resolution EDGE")[0];
      continue;
    }
    if (scene.resolution <= 0.0)
      throw LoadError(file, line, keyword, "comes before the resolution",
                      "start the scene with 'resolution EDGE'");
    MapPrimitive primitive;
    if (keyword == "box") {
      const auto v =
          numbers(words, 6, true, file, line, keyword, "box HX HY HZ X Y Z [ROLL PITCH YAW]");
      primitive = {Shape::box(v[0], v[1], v[2]), pose(v, 3)};
    } else if (keyword == "sphere") {
      const auto v = numbers(words, 4, false, file, line, keyword, "sphere R X Y Z");
      primitive = {Shape::sphere(v[0]), {Matrix3::Identity(), Vector3(v[1], v[2], v[3])}};
    } else if (keyword == "cylinder" || keyword == "capsule" || keyword == "cone") {
      const auto v = numbers(
          words, 5, true, file, line, keyword,
          keyword + " R " + (keyword == "cone" ? "HEIGHT" : "LENGTH") + " X Y Z [ROLL PITCH YAW]");
      const Shape shape = keyword == "cylinder"  ? Shape::cylinder(v[0], v[1])
                          : keyword == "capsule" ? Shape::capsule(v[0], v[1])
                                                 : Shape::cone(v[0], v[1]);
      primitive = {shape, pose(v, 2)};
    } else {
      throw LoadError(file, line, keyword, "unknown statement",
                      "one of resolution, box, sphere, cylinder, capsule, cone");
    }
    try {
      checkShape(primitive.shape, keyword);
    } catch (const LoadError& e) {
      throw LoadError(file, line, keyword, e.reason(), "the sizes come first, then the centre");
    }
    scene.primitives.push_back(primitive);
  }
  if (scene.primitives.empty())
    throw LoadError(file, 0, "scene", "no primitive",
                    "add a box, sphere, cylinder, capsule or cone");
  return scene;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: cosmos-make-map SCENE OUTPUT.bt|OUTPUT.ot\n";
    return 2;
  }
  try {
    const Scene scene = readScene(argv[1]);
    const int leaves = makeOccupancyMap(scene.primitives, scene.resolution, argv[2]);
    std::cout << "wrote " << argv[2] << ": " << scene.primitives.size() << " primitives, " << leaves
              << " occupied leaves at " << scene.resolution << " m\n";
  } catch (const LoadError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
