// Mesh files through loadMesh (assimp) and the convex hull the collision model builds of them.
// The first byte picks the format: 'o' OBJ, 'd' COLLADA, anything else STL; the rest is the file.
#include "collision/mesh.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const char* name = data[0] == 'o' ? "mesh.obj" : data[0] == 'd' ? "mesh.dae" : "mesh.stl";
  cosmos::fuzz::load([&] {
    const auto mesh =
        cosmos::loadMesh(cosmos::fuzz::write(name, cosmos::fuzz::text(data + 1, size - 1)),
                         cosmos::Vector3::Ones(), "mesh");
    cosmos::convexHull(*mesh, "mesh");
  });
  return 0;
}
