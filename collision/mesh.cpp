// Loading triangle meshes with assimp and validating them: a mesh that would give a wrong or NaN
// distance later is a load error naming the file and the element now.
#include "collision/mesh.hpp"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <sstream>
#include <unordered_map>

#include "core/error.hpp"

namespace cosmos {

namespace {

constexpr const char* kUseConvexHull = "build convex meshes with convexHull";

std::string format(const Vector3& v) {
  std::ostringstream out;
  out << v.x() << " " << v.y() << " " << v.z();
  return out.str();
}

/// Twice the triangle's area times its unit normal: (b − a) × (c − a).
Vector3 areaVector(const TriangleMesh& mesh, const std::array<int, 3>& t) {
  const Vector3& a = mesh.vertices[t[0]];
  return (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);
}

/// Adds the triangles of every mesh below `node`, placed by the accumulated node transforms and
/// scaled per axis.
void appendNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                const Vector3& scale, TriangleMesh& out) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  Matrix3 linear;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) linear(r, c) = transform[r][c];
  const Matrix3 S = scale.asDiagonal();
  // A mirroring transform turns counter-clockwise triangles clockwise: swap two corners back.
  const bool mirrored = (S * linear).determinant() < 0.0;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
    const int first = static_cast<int>(out.vertices.size());
    for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
      const aiVector3D p = transform * mesh.mVertices[i];
      out.vertices.push_back(S * Vector3(p.x, p.y, p.z));
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines (triangulated otherwise)
      const int a = first + static_cast<int>(face.mIndices[0]);
      const int b = first + static_cast<int>(face.mIndices[1]);
      const int c = first + static_cast<int>(face.mIndices[2]);
      out.triangles.push_back(mirrored ? std::array<int, 3>{a, c, b} : std::array<int, 3>{a, b, c});
    }
  }
  for (unsigned k = 0; k < node.mNumChildren; ++k)
    appendNode(scene, *node.mChildren[k], transform, scale, out);
}

// assimp 5.2's COLLADA reader trusts the file's numbers. It reads an index list (<p>, <h>) until
// the list's end, and a character that cannot start an integer stops its integer reader without
// advancing: one index of a 5 kB file turned into "2zgl7" made it push indices until 2.4 GB and
// beyond. And it reserves room for what elements declare (count, offset, the <vcount> entries)
// before reading them. So a COLLADA file is first checked on its text: index lists hold integers
// only, and no element declares more values than the file's size can hold (each takes a byte).
bool isCollada(const std::string& path, const std::string& head) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::string lower = head;
  for (std::string* s : {&ext, &lower})
    for (char& c : *s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".dae" || lower.find("<collada") != std::string::npos;
}

void checkColladaText(const std::string& path, const std::string& text,
                      const std::string& element) {
  const double bytes = static_cast<double>(text.size());
  const auto shown = [](double x) {
    std::ostringstream out;
    out << std::setprecision(15) << x;
    return out.str();
  };
  const auto fail = [&](std::size_t at, const std::string& reason) {
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
    throw LoadError(path, line, element, "COLLADA " + reason,
                    "export the mesh again: assimp 5.2 would read it without bound");
  };
  // The value of attribute `name` in the tag text (spaces around '=' removed), or -1.
  const auto attribute = [](const std::string& tag, const char* name) {
    const std::string key = std::string(" ") + name + "=";
    const std::size_t at = tag.find(key);
    if (at == std::string::npos) return -1.0;
    const char* value = tag.c_str() + at + key.size();
    if (*value == '"' || *value == '\'') ++value;
    return std::strtod(value, nullptr);
  };
  const std::string primitives = " triangles polylist polygons lines linestrips trifans tristrips ";
  std::string primitive;  // the primitive element open, if any
  double count = 0, maxOffset = 0, vertices = 0;
  for (std::size_t at = text.find('<'); at != std::string::npos; at = text.find('<', at + 1)) {
    const std::size_t end = text.find('>', at);
    if (end == std::string::npos) break;  // assimp's XML parser reports it
    std::string tag = text.substr(at, end - at);
    for (char& c : tag)
      if (std::isspace(static_cast<unsigned char>(c)) != 0) c = ' ';
    for (std::size_t k; (k = tag.find(" =")) != std::string::npos;) tag.erase(k, 1);
    for (std::size_t k; (k = tag.find("= ")) != std::string::npos;) tag.erase(k + 1, 1);
    const std::string name = tag.substr(1, tag.find_first_of(" /", 2) - 1);
    if (name == "/" + primitive) {
      // Its indices: (3 per primitive, or the <vcount> total) × (largest offset + 1).
      if (std::max(3 * count, vertices) * (maxOffset + 1) > bytes)
        fail(at, "<" + primitive + "> declares " + shown(count) +
                     " primitives of inputs at offsets up to " + shown(maxOffset) +
                     ": more indices than the file's " + shown(bytes) + " bytes hold");
      primitive.clear();
    }
    for (const char* key : {"count", "stride", "offset", "set"}) {
      const double value = attribute(tag, key);
      if (value > bytes)
        fail(at, "<" + name + "> declares " + key + "=" + shown(value) + ", more than the file's " +
                     shown(bytes) + " bytes hold");
    }
    if (primitives.find(" " + name + " ") != std::string::npos) {
      primitive = name;
      count = std::max(0.0, attribute(tag, "count"));
      maxOffset = vertices = 0;
    } else if (name == "input" && !primitive.empty()) {
      maxOffset = std::max(maxOffset, attribute(tag, "offset"));
    }
    if ((name != "p" && name != "h" && name != "vcount") || tag.back() == '/') continue;
    // An index list: integers up to its closing tag.
    const std::size_t close = text.find('<', end);
    if (close == std::string::npos) break;  // unclosed: assimp's XML parser reports it
    const std::size_t bad = text.find_first_not_of("0123456789+- \t\r\n\f", end + 1);
    if (bad < close || text.compare(close, 2, "</") != 0)
      fail(bad, "<" + name + "> holds '" + text.substr(bad, 1) +
                    "', not an integer (index lists are whitespace-separated integers)");
    if (name == "vcount") {
      std::istringstream list(text.substr(end + 1, close - end - 1));
      double v = 0;
      while (list >> v) vertices += std::max(0.0, v);
    }
  }
}
}  // namespace

double meshSize(const TriangleMesh& mesh) {
  if (mesh.vertices.empty()) return 0.0;
  Vector3 lo = mesh.vertices.front(), hi = lo;
  for (const Vector3& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return (hi - lo).norm();
}

bool zeroArea(const TriangleMesh& mesh, const std::array<int, 3>& triangle, double size) {
  return areaVector(mesh, triangle).norm() <= 1e-18 * size * size;
}

std::shared_ptr<const TriangleMesh> loadMesh(const std::string& path, const Vector3& scale,
                                             const std::string& element) {
  if (!scale.allFinite() || (scale.array() == 0.0).any())
    throw LoadError(path, 0, element,
                    "mesh scale (" + format(scale) + ") has a zero or non-finite factor",
                    "give three non-zero scale factors; a negative one mirrors the mesh");
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
    throw LoadError(path, 0, element, "mesh file not found",
                    "check the path; URDF mesh paths are relative to the URDF file's folder");
  if (std::filesystem::file_size(path, error) == 0)
    throw LoadError(path, 0, element, "mesh file is empty", "export the mesh again");

  {
    std::ifstream in(path, std::ios::binary);
    std::string head(4096, '\0');
    head.resize(static_cast<std::size_t>(in.read(head.data(), 4096).gcount()));
    if (isCollada(path, head)) {
      in.clear();
      in.seekg(0);
      const std::string text((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
      checkColladaText(path, text, element);
    }
  }
  Assimp::Importer importer;
  // ROS tools read a COLLADA file in the frame it was written in: <unit> applies, <up_axis>
  // (which assimp would turn into a rotation to y-up) does not.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyBool(AI_CONFIG_PP_FD_REMOVE, true);  // drop degenerate faces
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_FindDegenerates);
  if (scene == nullptr || scene->mRootNode == nullptr)
    throw LoadError(path, 0, element,
                    std::string("assimp cannot read the mesh: ") + importer.GetErrorString(),
                    "export it as STL, OBJ or COLLADA (.dae)");

  auto mesh = std::make_shared<TriangleMesh>();
  mesh->name = path;
  appendNode(*scene, *scene->mRootNode, aiMatrix4x4(), scale, *mesh);
  if (mesh->triangles.empty())
    throw LoadError(path, 0, element, "mesh file has no triangles",
                    "export the faces, not only points or lines");
  checkMesh(*mesh, element, path);
  return mesh;
}

void checkMesh(const TriangleMesh& mesh, const std::string& element, const std::string& file) {
  if (mesh.triangles.empty())
    throw LoadError(file, 0, element, "mesh '" + mesh.name + "' has no triangles");
  const int n = static_cast<int>(mesh.vertices.size());
  for (int i = 0; i < n; ++i)
    if (!mesh.vertices[i].allFinite())
      throw LoadError(file, 0, element,
                      "mesh '" + mesh.name + "' vertex " + std::to_string(i) + " is not finite (" +
                          format(mesh.vertices[i]) + ")");
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (const int v : mesh.triangles[t])
      if (v < 0 || v >= n)
        throw LoadError(file, 0, element,
                        "mesh '" + mesh.name + "' triangle " + std::to_string(t) +
                            " has vertex index " + std::to_string(v) + " but the mesh has " +
                            std::to_string(n) + " vertices");
  const double size = meshSize(mesh);
  for (const auto& t : mesh.triangles)
    if (!zeroArea(mesh, t, size)) return;
  throw LoadError(file, 0, element, "mesh '" + mesh.name + "' has only zero-area triangles",
                  "check the mesh scale and that the file holds surfaces");
}

void checkConvexMesh(const TriangleMesh& mesh, const std::string& element,
                     const std::string& file) {
  checkMesh(mesh, element, file);
  // Closed and consistently oriented: every directed edge once, and its reverse once.
  std::unordered_map<std::uint64_t, int> edges;
  const auto key = [](int a, int b) {
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
  };
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++edges[key(t[k], t[(k + 1) % 3])];
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (edges[key(a, b)] != 1 || edges[key(b, a)] != 1)
        throw LoadError(file, 0, element,
                        "convex mesh '" + mesh.name + "' is not closed at edge (" +
                            std::to_string(a) + ", " + std::to_string(b) +
                            "): it needs exactly one triangle on each side, in opposite directions",
                        kUseConvexHull);
    }
  }
  // Convex: every vertex behind or on every triangle's plane, within 1e-9 of the mesh size.
  const double size = meshSize(mesh);
  const double tolerance = 1e-9 * size;
  double sixVolume = 0.0;  // divergence theorem: 6 V = Σ a · (b × c)
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Vector3& a = mesh.vertices[tri[0]];
    sixVolume += a.dot(mesh.vertices[tri[1]].cross(mesh.vertices[tri[2]]));
    if (zeroArea(mesh, tri, size)) continue;  // no plane
    const Vector3 normal = areaVector(mesh, tri).normalized();
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      const double height = normal.dot(mesh.vertices[v] - a);
      if (height > tolerance) {
        std::ostringstream reason;
        reason << "convex mesh '" << mesh.name << "' is not convex: vertex " << v << " is "
               << height << " m in front of triangle " << t;
        throw LoadError(file, 0, element, reason.str(), kUseConvexHull);
      }
    }
  }
  if (sixVolume <= 1e-18 * size * size * size)
    throw LoadError(file, 0, element, "convex mesh '" + mesh.name + "' has no volume",
                    "a flat mesh can only be a general mesh (Shape::mesh)");
}

}  // namespace cosmos
