// MotionBenchMaker JSON through the loaders of cosmos benchmark mbm: the same input as a family
// file, a self-collision file (panda_spheres.json) and validity.json.
#include "app/commands/benchmark_command.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = cosmos::fuzz::write("family.json", cosmos::fuzz::text(data, size));
  cosmos::fuzz::load([&] { cosmos::loadMbmFamily(file); });
  cosmos::fuzz::load([&] { cosmos::loadMbmDisabledPairs(file); });
  cosmos::fuzz::load([&] { cosmos::loadMbmValidity(file); });
  return 0;
}
