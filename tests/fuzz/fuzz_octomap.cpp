// OctoMap files through loadOccupancyMap and the leaf walk that draws them. The first byte picks
// the format: 'o' .ot (full), anything else .bt (binary); the rest is the file.
#include "collision/occupancy_map.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const char* name = data[0] == 'o' ? "map.ot" : "map.bt";
  cosmos::fuzz::load([&] {
    const auto map =
        cosmos::loadOccupancyMap(cosmos::fuzz::write(name, cosmos::fuzz::text(data + 1, size - 1)));
    cosmos::occupiedLeafCubes(*map);
  });
  return 0;
}
