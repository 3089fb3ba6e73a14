// Identification logs through the CSV reader of cosmos identify --data (t, q, [q̇,] τ per row),
// for the planar 3R arm of worlds/robots.
#include "app/commands/identify_log.hpp"
#include "core/urdf.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const cosmos::Model model = cosmos::loadUrdf(COSMOS_WORLDS_DIR "/robots/planar3.urdf");
  cosmos::fuzz::load([&] {
    cosmos::loadIdentificationLog(cosmos::fuzz::write("log.csv", cosmos::fuzz::text(data, size)),
                                  model, cosmos::LogOptions{});
  });
  return 0;
}
