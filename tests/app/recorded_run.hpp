// A bundled world run with recording, and its run document, for the replay tests.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "app/output/replay.hpp"
#include "app/output/run_file.hpp"
#include "app/run/episode.hpp"
#include "app/world/world.hpp"
#include "core/error.hpp"

namespace cosmos::test {

struct RecordedRun {
  std::unique_ptr<Episode> episode;
  EpisodeResult result;
  nlohmann::json document;
};

/// worlds/FILE at seed 0 with recording, optionally cut short [s].
inline RecordedRun recordWorld(const std::string& file, double duration = 0.0) {
  WorldSpec world = instantiateWorld(loadWorld(std::string(COSMOS_WORLDS_DIR) + "/" + file), 0);
  if (duration > 0.0) world.simulation.duration = duration;
  EpisodeOptions options;
  options.record = true;
  RecordedRun r;
  r.episode = std::make_unique<Episode>(world, options);
  r.result = r.episode->run();
  r.document = runDocument(*r.episode, r.result);
  return r;
}

/// The message of the LoadError the replay scene of `document` throws (as read from run.json).
inline std::string replayErrorOf(const nlohmann::json& document) {
  try {
    replaySceneOfRun(document, "run.json");
  } catch (const LoadError& e) {
    return e.what();
  }
  return "no LoadError";
}

}  // namespace cosmos::test
