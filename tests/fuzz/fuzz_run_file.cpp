// Run files through what cosmos replay does with them (readRunFile, replaySceneOfRun) and the scene
// JSON that the replay page embeds. Written beside the folders of worlds/, so that a run file's
// relative URDF, mesh and map paths resolve as for a run of a bundled world.
#include "app/output/replay.hpp"
#include "app/output/run_file.hpp"
#include "fuzz_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cosmos::fuzz::linkWorldsFolders();
  const std::string run = cosmos::fuzz::write("run.json", cosmos::fuzz::text(data, size));
  cosmos::fuzz::load(
      [&] { cosmos::replaySceneJson(cosmos::replaySceneOfRun(cosmos::readRunFile(run), run)); });
  return 0;
}
