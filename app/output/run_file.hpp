// What a run leaves behind: the one-screen summary, the summary JSON, and the run file — the
// world as simulated (robot, obstacles with their motion, goals), the summary, the events and the
// recorded samples — as JSON, and its CSV export. The layout is documented in worlds/RUN_FORMAT.md;
// numbers are written with full double precision (shortest round-trip form), so JSON → CSV → JSON
// loses nothing.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "app/run/episode.hpp"

namespace cosmos {

/// The summary keys: world, seed, controller, success, reached, time_to_goal, collisions,
/// min_clearance, peak_torque, saturations, sim_time, wall_time, real_time_factor, and the details
/// listed in worlds/RUN_FORMAT.md.
nlohmann::json summaryJson(const EpisodeResult& result);

/// The summary of a run that could not run or finish (its episode threw `message`): not a
/// success, never as expected, the message as `error` and as its one failure.
nlohmann::json errorSummary(const WorldSpec& world, std::uint64_t seed, const std::string& message);

/// The summary for a terminal, about ten lines.
std::string formatSummary(const EpisodeResult& result);

/// The run file of an episode that has run (`result` from episode.run()).
nlohmann::json runDocument(const Episode& episode, const EpisodeResult& result);

/// Adds to a run document the keys of the plant's contact and constraints (run_file_physics.cpp):
/// `constraints` (the world's, as the plant holds them) and the samples' `contacts` and
/// `constraint_force`; nothing for a world without solid obstacles or constraints.
void addPhysicsKeys(nlohmann::json& document, const Episode& episode, const EpisodeResult& result);

/// Reads a run file; throws LoadError naming the file when it is not one.
nlohmann::json readRunFile(const std::string& path);

/// Writes a run document as CSV next to `path`: `path` (one row per sample), and, with `path`
/// without its extension as STEM, `STEM.pairs.csv` (one row per active pair per sample) and
/// `STEM.events.csv`. Written as one set (writeFileSetAtomically): a reader that finds `path`
/// finds the two others of the same run. Returns the three paths.
std::vector<std::string> writeRunCsv(const nlohmann::json& document, const std::string& path);

}  // namespace cosmos
