// World files through the loader and validator of cosmos validate and run (loadWorld, then
// instantiateWorld draws the randomised values). The input is the world file, written beside the
// folders of worlds/; after a line "#@part" the rest is part.yaml, which the world can include.
#include "app/world/world.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cosmos::fuzz::linkWorldsFolders();
  std::string world = cosmos::fuzz::text(data, size);
  std::string part;
  const std::string marker = "\n#@part\n";
  if (const std::size_t at = world.find(marker); at != std::string::npos) {
    part = world.substr(at + marker.size());
    world.resize(at);
  }
  cosmos::fuzz::write("part.yaml", part);
  cosmos::fuzz::load([&] {
    cosmos::instantiateWorld(cosmos::loadWorld(cosmos::fuzz::write("world.yaml", world)), 1);
  });
  return 0;
}
