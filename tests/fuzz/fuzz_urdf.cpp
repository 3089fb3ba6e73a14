// URDF files through loadUrdf (robots of worlds, cosmos identify and compare --model).
#include "core/urdf.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cosmos::fuzz::load(
      [&] { cosmos::loadUrdf(cosmos::fuzz::write("robot.urdf", cosmos::fuzz::text(data, size))); });
  return 0;
}
