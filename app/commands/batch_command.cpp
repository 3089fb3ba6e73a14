#include "app/commands/batch_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "app/output/atomic_file.hpp"
#include "app/output/format.hpp"
#include "app/output/replay.hpp"
#include "app/output/run_file.hpp"
#include "app/run/episode.hpp"
#include "app/world/world.hpp"
#include "core/error.hpp"

namespace cosmos {

namespace {

// "K/N" with 0 ≤ K < N.
void parseShard(const std::string& text, BatchOptions& options) {
  const std::size_t slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    std::size_t used = 0;
    const int k = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("K");
    const std::string rest = text.substr(slash + 1);
    const int n = std::stoi(rest, &used);
    if (used != rest.size()) throw std::invalid_argument("N");
    options.shardIndex = k;
    options.shardCount = n;
  } catch (const std::exception&) {
    throw LoadError("", 0, "--shard", "expected K/N, got '" + text + "'",
                    "K is the 0-based shard index, N the number of shards: --shard 0/4");
  }
}

void writeOutputs(const BatchReport& report, const std::string& out, const std::string& junit) {
  if (!out.empty()) writeFileAtomically(out, jsonText(batchJson(report), 1) + "\n");
  if (!junit.empty()) writeFileAtomically(junit, junitXml(report));
}

// A relative file path as a URL path: every byte but unreserved characters and '/' as %XX.
std::string urlPath(const std::string& path) {
  static const char* hex = "0123456789ABCDEF";
  std::string url;
  for (const char c : path) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '-' || c == '.' || c == '_' || c == '~' || c == '/') {
      url += c;
    } else {
      url += '%';
      url += hex[u >> 4];
      url += hex[u & 15];
    }
  }
  return url;
}

// The HTML report: the first kReplayedFailures runs not as expected (and not an error) re-run with
// recording, each replay page written to REPORT.replays/, then the page linking them.
void writeHtmlReport(const BatchReport& report, const std::string& html, bool quiet) {
  const std::filesystem::path page(html);
  const std::string folder = page.stem().string() + ".replays";
  std::map<int, std::string> replays;
  std::map<int, WorldSpec> worlds;
  std::vector<const BatchRun*> failures;
  for (const BatchRun& r : report.runs) {
    // A run that threw has no trajectory to replay; the report lists its error.
    if (!r.summary.value("as_expected", false) && !r.summary.contains("error"))
      failures.push_back(&r);
  }
  const std::size_t count = std::min<std::size_t>(failures.size(), kReplayedFailures);
  for (std::size_t k = 0; k < count; ++k) {
    const BatchRun& r = *failures[k];
    if (worlds.count(r.world) == 0)
      worlds.emplace(r.world, loadWorld(report.options.worlds[r.world]));
    EpisodeOptions options;
    options.controller = report.options.controller;
    options.record = true;
    Episode episode(instantiateWorld(worlds.at(r.world), r.seed), options);
    const EpisodeResult result = episode.run();
    const std::string name = folder + "/" + runFileStem(report, r) + ".html";
    const std::filesystem::path target = page.parent_path() / name;
    std::filesystem::create_directories(target.parent_path());
    writeReplayHtml(replaySceneOfRun(runDocument(episode, result), report.options.worlds[r.world]),
                    target.string());
    replays.emplace(r.index, urlPath(name));
    if (!quiet) std::cerr << "replay " << k + 1 << "/" << count << ": " << target.string() << "\n";
  }
  writeFileAtomically(html, batchReportHtml(report, replays, kReplayedFailures));
}

int exitCode(const BatchReport& report) {
  const std::size_t expected =
      shardRuns(report.totalRuns, report.options.shardIndex, report.options.shardCount).size();
  return batchPassed(report) && report.runs.size() == expected ? 0 : 1;
}

}  // namespace

int runBatchCommand(BatchArguments a) {
  if (!a.shard.empty()) parseShard(a.shard, a.options);
  if (!a.html.empty()) checkReplayPagePath(a.html);
  std::optional<BatchReport> resume;
  if (!a.report.empty() && std::filesystem::exists(a.report)) {
    resume = readBatchReport(a.report);
  }
  const bool tty = isatty(fileno(stderr)) != 0;
  const auto start = std::chrono::steady_clock::now();
  int notAsExpected = 0;
  const BatchProgress progress = [&](int done, int total, const BatchRun& run) {
    if (!run.summary.value("as_expected", false)) ++notAsExpected;
    if (a.quiet) return;
    if (tty) {
      // One line redrawn in place: a bar, the count, the runs not as expected, an estimate.
      const int width = 30;
      const int filled = total > 0 ? width * done / total : width;
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const int resumed = resume ? static_cast<int>(resume->runs.size()) : 0;
      const double rate = done > resumed ? elapsed / (done - resumed) : 0.0;
      std::cerr << "\r[" << std::string(filled, '#') << std::string(width - filled, '.') << "] "
                << done << "/" << total << "  " << notAsExpected << " not as expected  ETA "
                << static_cast<int>(rate * (total - done) + 0.5) << " s   " << std::flush;
      if (done == total) std::cerr << "\n";
    } else {
      std::cerr << done << "/" << total << " " << run.summary.value("world", "") << " seed "
                << run.seed << ": " << (run.summary.value("success", false) ? "PASS" : "FAIL")
                << (run.summary.value("as_expected", false) ? "" : " (not as expected)") << "\n";
    }
  };
  const std::function<void(const BatchReport&)> save = [&](const BatchReport& r) {
    if (!a.report.empty()) writeFileAtomically(a.report, jsonText(batchJson(r), 1) + "\n");
  };
  if (resume && !a.quiet) {
    std::cerr << "resuming from " << a.report << ": " << resume->runs.size()
              << " runs already done\n";
  }
  const BatchReport report = runBatch(a.options, resume ? &*resume : nullptr, progress, save);
  writeOutputs(report, a.report, a.junit);
  if (!a.options.csvDir.empty()) {
    writeFileAtomically((std::filesystem::path(a.options.csvDir) / "runs.csv").string(),
                        batchRunsCsv(report));
  }
  if (!a.html.empty()) writeHtmlReport(report, a.html, a.quiet);
  if (!a.quiet) std::cout << formatBatchTable(report);
  return exitCode(report);
}

int runMergeCommand(const std::vector<std::string>& files, const std::string& out,
                    const std::string& junit) {
  std::vector<BatchReport> reports;
  for (const std::string& f : files) reports.push_back(readBatchReport(f));
  const BatchReport merged = mergeReports(reports, files);
  writeOutputs(merged, out, junit);
  std::cout << formatBatchTable(merged);
  return exitCode(merged);
}

}  // namespace cosmos
