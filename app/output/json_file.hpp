// Reading a JSON input file (run files, batch reports, MotionBenchMaker problems, state lists):
// every failure is a LoadError naming the file.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace cosmos {

/// The JSON document in `path`. Throws LoadError "cannot open file" (with `openHint`) or
/// "malformed JSON: …" (with `parseHint`), the latter also for numbers out of range (`1e999`).
nlohmann::json readJsonFile(const std::string& path, const std::string& openHint = {},
                            const std::string& parseHint = {});

}  // namespace cosmos
