// `cosmos run`, `cosmos export` and `cosmos replay`: one world run with its summary, run file, CSV
// and replay page, the conversion of a run file, and the replay page of a run file.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace cosmos {

struct RunArguments {
  std::string world;                  ///< WORLD.yaml
  std::optional<std::uint64_t> seed;  ///< default: the world's simulation.seed
  std::string controller;             ///< law overriding the world's
  std::string out;                    ///< FILE.json (run file) or FILE.csv
  std::string summary;                ///< summary JSON
  std::string html;                   ///< replay page OUT.html (app/output/replay.hpp)
  bool quiet = false;
};

/// Loads, runs and reports one world. Returns the exit code: 0 when the success criteria hold, 1
/// when they do not. Throws LoadError (WorldError) for bad input.
int runWorld(const RunArguments& arguments);

/// Writes the replay page of RUN.json (cosmos run --out RUN.json) to `html`. Returns 0; throws
/// LoadError for a file that is not a run file or whose robot, mesh or map files are missing, and
/// std::runtime_error when this build has no replay page.
int runReplay(const std::string& run, const std::string& html);

/// Converts RUN.json to `format` ("csv" or "json") at `out` (default: beside the input). Returns
/// 0; throws LoadError for a file that is not a run file.
int runExport(const std::string& run, const std::string& format, std::string out);

}  // namespace cosmos
