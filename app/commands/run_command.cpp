#include "app/commands/run_command.hpp"

#include <filesystem>
#include <iostream>

#include "app/output/atomic_file.hpp"
#include "app/output/format.hpp"
#include "app/output/replay.hpp"
#include "app/output/run_file.hpp"
#include "app/run/episode.hpp"
#include "app/world/world.hpp"
#include "core/error.hpp"

namespace cosmos {

namespace {

std::string extensionOf(const std::string& path) {
  return std::filesystem::path(path).extension().string();
}

}  // namespace

int runWorld(const RunArguments& a) {
  if (!a.out.empty() && extensionOf(a.out) != ".json" && extensionOf(a.out) != ".csv") {
    throw LoadError(a.out, 0, "--out", "unknown output format",
                    "name the file FILE.json or FILE.csv");
  }
  if (!a.html.empty()) checkReplayPagePath(a.html);
  WorldSpec world = loadWorld(a.world);
  const std::uint64_t seed = a.seed.value_or(world.simulation.seed);
  EpisodeOptions options;
  options.controller = a.controller;
  options.record = !a.out.empty() || !a.html.empty();
  Episode episode(instantiateWorld(std::move(world), seed), options);
  const EpisodeResult result = episode.run();
  if (!a.quiet) std::cout << formatSummary(result);
  if (options.record) {
    const nlohmann::json doc = runDocument(episode, result);
    if (extensionOf(a.out) == ".json") {
      writeFileAtomically(a.out, jsonText(doc) + "\n");
    } else if (!a.out.empty()) {
      writeRunCsv(doc, a.out);
    }
    if (!a.html.empty()) writeReplayHtml(replaySceneOfRun(doc, a.world), a.html);
  }
  if (!a.summary.empty()) {
    writeFileAtomically(a.summary, jsonText(summaryJson(result), 2) + "\n");
  }
  return result.success ? 0 : 1;
}

int runReplay(const std::string& run, const std::string& html) {
  checkReplayPagePath(html);
  writeReplayHtml(replaySceneOfRun(readRunFile(run), run), html);
  std::cout << html << "\n";
  return 0;
}

int runExport(const std::string& run, const std::string& format, std::string out) {
  const nlohmann::json doc = readRunFile(run);
  if (out.empty()) {
    std::filesystem::path p(run);
    p.replace_extension(format == "csv" ? ".csv" : ".export.json");
    out = p.string();
  }
  if (format == "csv") {
    for (const std::string& f : writeRunCsv(doc, out)) std::cout << f << "\n";
  } else {
    writeFileAtomically(out, jsonText(doc, 1) + "\n");
    std::cout << out << "\n";
  }
  return 0;
}

}  // namespace cosmos
