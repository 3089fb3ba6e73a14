// The MotionBenchMaker files of `cosmos benchmark mbm` read (planner/README.md §5): the family
// list of index.json, a family's problems (start, goal, obstacles), the SRDF's disabled collision
// pairs and the reference validity of each problem; every problem a LoadError naming the file and
// the element.

#include "app/commands/benchmark_command.hpp"

#include <algorithm>
#include <filesystem>

#include "app/output/json_file.hpp"
#include "core/error.hpp"

namespace cosmos {

namespace {

using nlohmann::json;

json readJson(const std::string& path) {
  return readJsonFile(path, "give the MotionBenchMaker folder, e.g. shared/benchmarks/mbm");
}

/// obj[key], which must exist and have the given type.
const json& field(const json& obj, const char* key, json::value_t type, const std::string& file,
                  const std::string& element) {
  if (!obj.is_object() || !obj.contains(key))
    throw LoadError(file, 0, element, std::string("missing field '") + key + "'");
  const json& v = obj.at(key);
  const bool numberOk = type == json::value_t::number_float && v.is_number();
  if (v.type() != type && !numberOk)
    throw LoadError(file, 0, element + "." + key,
                    std::string("expected ") + json(type).type_name() + ", found " + v.type_name());
  return v;
}

double number(const json& obj, const char* key, const std::string& file,
              const std::string& element) {
  return field(obj, key, json::value_t::number_float, file, element).get<double>();
}

VectorX numbers(const json& array, int size, const std::string& file, const std::string& element) {
  if (!array.is_array() || static_cast<int>(array.size()) != size)
    throw LoadError(file, 0, element, "expected an array of " + std::to_string(size) + " numbers");
  VectorX v(size);
  for (int i = 0; i < size; ++i) {
    if (!array[i].is_number())
      throw LoadError(file, 0, element, "entry " + std::to_string(i) + " is not a number");
    v[i] = array[i].get<double>();
  }
  return v;
}

MbmObstacle readObstacle(const json& o, const std::string& file, const std::string& element) {
  MbmObstacle obstacle;
  obstacle.name = field(o, "name", json::value_t::string, file, element).get<std::string>();
  const std::string where = element + " '" + obstacle.name + "'";
  const std::string type = field(o, "type", json::value_t::string, file, where).get<std::string>();
  const VectorX p = numbers(field(o, "position", json::value_t::array, file, where), 3, file,
                            where + ".position");
  const VectorX q = numbers(field(o, "quat_wxyz", json::value_t::array, file, where), 4, file,
                            where + ".quat_wxyz");
  // The source quaternions are unit to 1e-9 and not renormalised by the converter (README).
  obstacle.pose.R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  obstacle.pose.p = p;
  if (type == "box") {
    const VectorX h = numbers(field(o, "half_extents", json::value_t::array, file, where), 3, file,
                              where + ".half_extents");
    obstacle.shape = Shape::box(h[0], h[1], h[2]);
  } else if (type == "cylinder") {
    obstacle.shape =
        Shape::cylinder(number(o, "radius", file, where), number(o, "length", file, where));
  } else if (type == "sphere") {
    obstacle.shape = Shape::sphere(number(o, "radius", file, where));
  } else {
    throw LoadError(file, 0, where + ".type", "unknown obstacle type '" + type + "'",
                    "box, cylinder or sphere");
  }
  checkShape(obstacle.shape, where, file);
  return obstacle;
}

}  // namespace

std::vector<std::string> loadMbmFamilyNames(const std::string& dir) {
  const std::string file = dir + "/index.json";
  std::vector<std::string> names;
  if (!std::filesystem::exists(file)) {
    if (!std::filesystem::is_directory(dir))
      throw LoadError(dir, 0, "", "no such folder",
                      "give the MotionBenchMaker folder, e.g. shared/benchmarks/mbm");
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
      const std::filesystem::path& path = entry.path();
      if (path.extension() != ".json" || !entry.is_regular_file()) continue;
      const json doc = readJson(path.string());
      if (doc.is_object() && doc.value("format", "") == "mbm-neutral-json/1")
        names.push_back(path.stem().string());
    }
    if (error || names.empty())
      throw LoadError(dir, 0, "", "no index.json and no MotionBenchMaker family file",
                      "a family file FAMILY.json has \"format\": \"mbm-neutral-json/1\"");
    std::sort(names.begin(), names.end());
    return names;
  }
  const json index = readJson(file);
  for (const auto& [name, entry] :
       field(index, "families", json::value_t::object, file, "index").items())
    names.push_back(name);
  return names;
}

std::vector<MbmProblem> loadMbmFamily(const std::string& file) {
  const json doc = readJson(file);
  const std::string family =
      field(doc, "family", json::value_t::string, file, "family file").get<std::string>();
  std::vector<MbmProblem> problems;
  const json& list = field(doc, "problems", json::value_t::array, file, "family file");
  for (std::size_t k = 0; k < list.size(); ++k) {
    const json& p = list[k];
    MbmProblem problem;
    const std::string element = "problems[" + std::to_string(k) + "]";
    problem.id = field(p, "id", json::value_t::string, file, element).get<std::string>();
    const std::string where = "problem '" + problem.id + "'";
    problem.family = family;
    const json& start = field(p, "start", json::value_t::array, file, where);
    problem.start = numbers(start, static_cast<int>(start.size()), file, where + ".start");
    const json& goals = field(p, "goals", json::value_t::array, file, where);
    if (goals.size() != 1)
      throw LoadError(file, 0, where + ".goals", "expected exactly one goal configuration",
                      "MotionBenchMaker problems as VAMP packs them have one joint goal");
    problem.goal =
        numbers(goals[0], static_cast<int>(problem.start.size()), file, where + ".goals[0]");
    const json& obstacles = field(p, "obstacles", json::value_t::array, file, where);
    for (std::size_t j = 0; j < obstacles.size(); ++j)
      problem.obstacles.push_back(
          readObstacle(obstacles[j], file, where + " obstacle " + std::to_string(j)));
    problems.push_back(std::move(problem));
  }
  return problems;
}

std::vector<std::pair<std::string, std::string>> loadMbmDisabledPairs(const std::string& file) {
  const json doc = readJson(file);
  const json& self = field(doc, "self_collision", json::value_t::object, file, "robot");
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const json& p : field(self, "disabled_pairs", json::value_t::array, file, "self_collision"))
    pairs.emplace_back(
        field(p, "link1", json::value_t::string, file, "disabled pair").get<std::string>(),
        field(p, "link2", json::value_t::string, file, "disabled pair").get<std::string>());
  return pairs;
}

std::map<std::string, MbmReferenceValidity> loadMbmValidity(const std::string& file) {
  const json doc = readJson(file);
  std::map<std::string, MbmReferenceValidity> validity;
  for (const auto& [id, entry] :
       field(doc, "problems", json::value_t::object, file, "validity").items()) {
    const json& capsule = field(entry, "urdf_capsule", json::value_t::object, file, id);
    validity[id] = {field(capsule, "start_valid", json::value_t::boolean, file, id).get<bool>(),
                    field(capsule, "goal_valid", json::value_t::boolean, file, id).get<bool>()};
  }
  return validity;
}

}  // namespace cosmos
