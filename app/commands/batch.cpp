#include "app/commands/batch.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "app/commands/parallel.hpp"
#include "app/output/format.hpp"
#include "app/output/json_file.hpp"
#include "app/output/run_file.hpp"
#include "app/run/episode.hpp"
#include "app/world/world.hpp"
#include "core/controller_factory.hpp"
#include "core/error.hpp"

namespace cosmos {

using nlohmann::json;

namespace {

constexpr int kReportVersion = 1;

// Nearest-rank percentile of sorted values.
double percentile(const std::vector<double>& sorted, double p) {
  const std::size_t n = sorted.size();
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(n)));
  return sorted[std::clamp<std::size_t>(rank, 1, n) - 1];
}

bool asExpected(const json& summary) { return summary.value("as_expected", false); }

// The per-world figures of the table.
struct WorldStats {
  int runs = 0, passed = 0, collisions = 0, collided = 0;
  bool expectFail = false;
  std::vector<double> clearance, timeToGoal;  // sorted
};

WorldStats worldStats(const BatchReport& report, std::size_t w) {
  WorldStats st;
  for (const BatchRun& r : report.runs) {
    if (r.world != static_cast<int>(w)) continue;
    ++st.runs;
    if (asExpected(r.summary)) ++st.passed;
    const int c = r.summary.value("collisions", 0);
    st.collisions += c;
    if (c > 0) ++st.collided;
    st.expectFail = st.expectFail || r.summary.value("expect", "pass") == "fail";
    st.clearance.push_back(r.summary.value("min_clearance", 0.0));
    if (r.summary.contains("time_to_goal") && r.summary["time_to_goal"].is_number()) {
      st.timeToGoal.push_back(r.summary["time_to_goal"].get<double>());
    }
  }
  std::sort(st.clearance.begin(), st.clearance.end());
  std::sort(st.timeToGoal.begin(), st.timeToGoal.end());
  return st;
}

std::string percentileText(const std::vector<double>& sorted, double p, int digits) {
  return sorted.empty() ? std::string("-") : fixed(percentile(sorted, p), digits);
}

// Why a run is not as its world expects, in words.
std::string failureReason(const json& summary) {
  if (summary.value("success", false)) return "passed, but the world expects failure";
  std::vector<std::string> reasons;
  for (const json& f : summary.value("failures", json::array())) {
    reasons.push_back(f.get<std::string>());
  }
  return joinList(reasons, "; ");
}

// The command that reproduces a run.
std::string reproduceCommand(const BatchReport& report, const BatchRun& r) {
  return "cosmos run " + report.options.worlds[r.world] + " --seed " + std::to_string(r.seed) +
         (report.options.controller.empty() ? "" : " --controller " + report.options.controller);
}

}  // namespace

std::string runFileStem(const BatchReport& report, const BatchRun& run) {
  const std::set<std::string> unique(report.names.begin(), report.names.end());
  const std::string& name = report.names[run.world];
  return (unique.size() == report.names.size() ? name : std::to_string(run.world) + "_" + name) +
         "_seed" + std::to_string(run.seed);
}

std::vector<int> shardRuns(int totalRuns, int shardIndex, int shardCount) {
  std::vector<int> runs;
  for (int i = shardIndex; i < totalRuns; i += shardCount) runs.push_back(i);
  return runs;
}

BatchReport runBatch(const BatchOptions& options, const BatchReport* resume,
                     const BatchProgress& progress,
                     const std::function<void(const BatchReport&)>& save) {
  if (options.seeds < 1) throw LoadError("", 0, "--seeds", "must be at least 1");
  if (options.shardCount < 1 || options.shardIndex < 0 ||
      options.shardIndex >= options.shardCount) {
    throw LoadError("", 0, "--shard", "K/N needs 0 ≤ K < N", "e.g. --shard 0/4 … --shard 3/4");
  }
  if (!options.controller.empty()) {
    const auto& names = controllerNames();
    if (std::find(names.begin(), names.end(), options.controller) == names.end()) {
      throw LoadError("", 0, "--controller", "unknown controller '" + options.controller + "'",
                      "known: " + joinList(names));
    }
  }
  // Every world first, every problem of every file reported together.
  std::vector<WorldSpec> worlds;
  std::vector<Problem> problems;
  for (const std::string& file : options.worlds) {
    try {
      worlds.push_back(loadWorld(file));
    } catch (const WorldError& e) {
      problems.insert(problems.end(), e.problems().begin(), e.problems().end());
    }
  }
  if (!problems.empty()) throw WorldError(problems);

  BatchReport report;
  report.options = options;
  for (const WorldSpec& w : worlds) report.names.push_back(w.name);
  report.totalRuns = static_cast<int>(worlds.size()) * options.seeds;
  const std::vector<int> mine = shardRuns(report.totalRuns, options.shardIndex, options.shardCount);
  std::set<int> done;
  if (resume != nullptr) {
    if (!sameBatch(*resume, report) || resume->options.shardIndex != options.shardIndex ||
        resume->options.shardCount != options.shardCount) {
      throw LoadError("", 0, "--report",
                      "the existing report is of a different batch (worlds, seeds, controller or "
                      "shard differ)",
                      "delete it or write the report elsewhere");
    }
    report.runs = resume->runs;
    report.wallTime = resume->wallTime;
    for (const BatchRun& r : report.runs) done.insert(r.index);
  }
  std::vector<int> todo;
  for (const int i : mine) {
    if (done.count(i) == 0) todo.push_back(i);
  }
  if (!options.csvDir.empty()) std::filesystem::create_directories(options.csvDir);

  const auto start = std::chrono::steady_clock::now();
  auto lastSave = start;
  std::mutex mutex;  // the report and its snapshots
  auto sorted = [](BatchReport r) {
    std::sort(r.runs.begin(), r.runs.end(),
              [](const BatchRun& a, const BatchRun& b) { return a.index < b.index; });
    return r;
  };
  // A run that throws is a failed run of the report (errorSummary), never the end of the batch;
  // a failure of the progress or save callbacks stops it, the runs finished by then saved first.
  std::exception_ptr failure;
  bool saved = false;
  try {
    parallelFor(static_cast<int>(todo.size()), std::max(1, options.jobs), [&](int k) {
      BatchRun run;
      run.index = todo[k];
      run.world = run.index / options.seeds;
      run.seed = options.firstSeed + static_cast<std::uint64_t>(run.index % options.seeds);
      try {
        EpisodeOptions eo;
        eo.controller = options.controller;
        eo.record = !options.csvDir.empty();
        Episode episode(instantiateWorld(worlds[run.world], run.seed), eo);
        const EpisodeResult result = episode.run();
        run.summary = summaryJson(result);
        if (!options.csvDir.empty()) {
          const std::filesystem::path csv =
              std::filesystem::path(options.csvDir) / (runFileStem(report, run) + ".csv");
          writeRunCsv(runDocument(episode, result), csv.string());
        }
      } catch (const std::exception& e) {
        run.summary = errorSummary(worlds[run.world], run.seed, e.what());
      }
      const std::lock_guard<std::mutex> lock(mutex);
      report.runs.push_back(run);
      if (progress)
        progress(static_cast<int>(report.runs.size()), static_cast<int>(mine.size()), run);
      const auto now = std::chrono::steady_clock::now();
      // The first finished run is saved at once, then at most once a second.
      if (save && (!saved || now - lastSave > std::chrono::seconds(1))) {
        saved = true;
        lastSave = now;
        BatchReport snapshot = sorted(report);
        snapshot.wallTime += std::chrono::duration<double>(now - start).count();
        save(snapshot);
      }
    });
  } catch (...) {
    failure = std::current_exception();
  }
  report = sorted(std::move(report));
  report.wallTime +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (save) save(report);
  if (failure) std::rethrow_exception(failure);
  return report;
}

bool batchPassed(const BatchReport& report) {
  return std::all_of(report.runs.begin(), report.runs.end(),
                     [](const BatchRun& r) { return asExpected(r.summary); });
}

json batchJson(const BatchReport& report) {
  json worlds = json::array();
  for (std::size_t w = 0; w < report.options.worlds.size(); ++w) {
    worlds.push_back({{"file", report.options.worlds[w]}, {"name", report.names[w]}});
  }
  json runs = json::array();
  for (const BatchRun& r : report.runs) {
    runs.push_back(
        {{"index", r.index}, {"world", r.world}, {"seed", r.seed}, {"summary", r.summary}});
  }
  return {{"format", "cosmos-batch"},
          {"version", kReportVersion},
          {"worlds", worlds},
          {"seeds", report.options.seeds},
          {"first_seed", report.options.firstSeed},
          {"controller", report.options.controller},
          {"shard", {report.options.shardIndex, report.options.shardCount}},
          {"total_runs", report.totalRuns},
          {"wall_time", report.wallTime},
          {"passed", batchPassed(report)},
          {"runs", runs}};
}

BatchReport batchFromJson(const json& j, const std::string& file) {
  if (!j.is_object() || j.value("format", "") != "cosmos-batch") {
    throw LoadError(file, 0, "format", "not a cosmos batch report",
                    "write one with cosmos batch … --report REPORT.json");
  }
  if (j.value("version", 0) != kReportVersion) {
    throw LoadError(file, 0, "version", "unsupported batch-report version");
  }
  try {
    BatchReport r;
    for (const json& w : j.at("worlds")) {
      r.options.worlds.push_back(w.at("file").get<std::string>());
      r.names.push_back(w.at("name").get<std::string>());
    }
    r.options.seeds = j.at("seeds").get<int>();
    r.options.firstSeed = j.at("first_seed").get<std::uint64_t>();
    r.options.controller = j.at("controller").get<std::string>();
    r.options.shardIndex = j.at("shard").at(0).get<int>();
    r.options.shardCount = j.at("shard").at(1).get<int>();
    r.totalRuns = j.at("total_runs").get<int>();
    r.wallTime = j.at("wall_time").get<double>();
    for (const json& run : j.at("runs")) {
      BatchRun b;
      b.index = run.at("index").get<int>();
      b.world = run.at("world").get<int>();
      b.seed = run.at("seed").get<std::uint64_t>();
      b.summary = run.at("summary");
      if (b.index < 0 || b.index >= r.totalRuns || b.world < 0 ||
          b.world >= static_cast<int>(r.names.size())) {
        throw LoadError(file, 0, "runs", "run " + std::to_string(b.index) + " is out of range");
      }
      r.runs.push_back(std::move(b));
    }
    return r;
  } catch (const json::exception& e) {
    throw LoadError(file, 0, "", std::string("malformed batch report: ") + e.what());
  }
}

BatchReport readBatchReport(const std::string& path) {
  return batchFromJson(readJsonFile(path, {},
                                    "a batch killed while writing leaves the previous report "
                                    "intact; this file is not one"),
                       path);
}

bool sameBatch(const BatchReport& a, const BatchReport& b) {
  return a.options.worlds == b.options.worlds && a.names == b.names &&
         a.options.seeds == b.options.seeds && a.options.firstSeed == b.options.firstSeed &&
         a.options.controller == b.options.controller && a.totalRuns == b.totalRuns;
}

BatchReport mergeReports(const std::vector<BatchReport>& reports,
                         const std::vector<std::string>& files) {
  if (reports.empty()) throw LoadError("", 0, "merge", "no reports to merge");
  BatchReport merged = reports.front();
  merged.runs.clear();
  merged.wallTime = 0.0;
  merged.options.shardIndex = 0;
  merged.options.shardCount = 1;
  std::map<int, BatchRun> runs;
  for (std::size_t k = 0; k < reports.size(); ++k) {
    if (!sameBatch(reports[k], reports.front())) {
      throw LoadError(files[k], 0, "", "a report of a different batch than " + files.front(),
                      "merge the shards of one batch: the same worlds, seeds and controller");
    }
    merged.wallTime += reports[k].wallTime;
    for (const BatchRun& r : reports[k].runs) runs.emplace(r.index, r);
  }
  for (auto& [index, run] : runs) merged.runs.push_back(std::move(run));
  return merged;
}

std::string formatBatchTable(const BatchReport& report) {
  std::ostringstream s;
  const std::size_t nameWidth = [&] {
    std::size_t w = 5;
    for (const std::string& n : report.names) w = std::max(w, n.size() + 2);
    return w;
  }();
  s << std::left << std::setw(static_cast<int>(nameWidth)) << "world" << std::right << std::setw(6)
    << "runs" << std::setw(7) << "pass" << std::setw(8) << "rate" << std::setw(12) << "collisions"
    << "   clearance p5 / p50 [m]"
    << "   time to goal p50 / p95 [s]\n";
  for (std::size_t w = 0; w < report.names.size(); ++w) {
    const WorldStats st = worldStats(report, w);
    s << std::left << std::setw(static_cast<int>(nameWidth)) << report.names[w] << std::right
      << std::setw(6) << st.runs << std::setw(7) << st.passed << std::setw(7)
      << (st.runs > 0 ? fixed(100.0 * st.passed / st.runs, 1) : std::string("-")) << "%"
      << std::setw(12)
      << (std::to_string(st.collisions) +
          (st.collided > 0 ? " (" + std::to_string(st.collided) + ")" : ""));
    s << "   " << std::setw(9) << percentileText(st.clearance, 5, 4) << " / " << std::setw(7)
      << percentileText(st.clearance, 50, 4);
    s << "   " << std::setw(10) << percentileText(st.timeToGoal, 50, 3) << " / " << std::setw(7)
      << percentileText(st.timeToGoal, 95, 3);
    if (st.expectFail) s << "   (expected to fail)";
    s << "\n";
  }
  int unexpected = 0;
  for (const BatchRun& r : report.runs) {
    if (asExpected(r.summary)) continue;
    if (unexpected++ == 0) s << "\nfailures:\n";
    s << "  " << report.names[r.world] << " seed " << r.seed << ": " << failureReason(r.summary)
      << "\n      " << reproduceCommand(report, r) << "\n";
  }
  const int expected = static_cast<int>(
      shardRuns(report.totalRuns, report.options.shardIndex, report.options.shardCount).size());
  s << "\n" << report.runs.size() << " runs";
  if (static_cast<int>(report.runs.size()) < expected) {
    s << " of " << expected << " (" << expected - static_cast<int>(report.runs.size())
      << " missing)";
  }
  s << ", " << report.runs.size() - static_cast<std::size_t>(unexpected) << " as expected, "
    << unexpected << " not; wall " << fixed(report.wallTime, 2) << " s\n";
  return s.str();
}

std::string batchRunsCsv(const BatchReport& report) {
  const std::vector<std::string> keys = {"success",       "as_expected",  "reached",
                                         "goals",         "time_to_goal", "collisions",
                                         "min_clearance", "peak_torque",  "saturations",
                                         "sim_time",      "wall_time",    "real_time_factor"};
  std::string text = "index,world,seed," + joinList(keys, ",") + "\n";
  for (const BatchRun& r : report.runs) {
    text += std::to_string(r.index);
    text += ',';
    text += report.names[r.world];
    text += ',';
    text += std::to_string(r.seed);
    for (const std::string& key : keys) {
      text += ',';
      const json& v = r.summary.contains(key) ? r.summary[key] : json(nullptr);
      if (!v.is_null()) text += jsonText(v);
    }
    text += '\n';
  }
  return text;
}

std::string junitXml(const BatchReport& report) {
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  int failures = 0, skipped = 0;
  double time = 0.0;
  for (const BatchRun& r : report.runs) {
    if (!asExpected(r.summary)) ++failures;
    if (r.summary.value("expect", "pass") == "fail" && asExpected(r.summary)) ++skipped;
    time += r.summary.value("wall_time", 0.0);
  }
  s << "<testsuites name=\"cosmos batch\" tests=\"" << report.runs.size() << "\" failures=\""
    << failures << "\" skipped=\"" << skipped << "\" time=\"" << time << "\">\n";
  for (std::size_t w = 0; w < report.names.size(); ++w) {
    std::ostringstream cases;
    int n = 0, f = 0, k = 0;
    double t = 0.0;
    for (const BatchRun& r : report.runs) {
      if (r.world != static_cast<int>(w)) continue;
      ++n;
      const double wall = r.summary.value("wall_time", 0.0);
      t += wall;
      cases << "    <testcase classname=\"" << escapeMarkup(report.names[w]) << "\" name=\"seed "
            << r.seed << "\" time=\"" << wall << "\"";
      const bool expectFail = r.summary.value("expect", "pass") == "fail";
      if (asExpected(r.summary) && !expectFail) {
        cases << "/>\n";
        continue;
      }
      cases << ">\n";
      std::vector<std::string> reasons;
      for (const json& x : r.summary.value("failures", json::array())) {
        reasons.push_back(x.get<std::string>());
      }
      if (asExpected(r.summary)) {
        ++k;
        cases << "      <skipped message=\"expected to fail: "
              << escapeMarkup(joinList(reasons, "; ")) << "\"/>\n";
      } else {
        ++f;
        const std::string message = r.summary.value("success", false)
                                        ? std::string("passed, but the world expects failure")
                                        : joinList(reasons, "; ");
        cases << "      <failure message=\"" << escapeMarkup(message) << "\">cosmos run "
              << escapeMarkup(report.options.worlds[w]) << " --seed " << r.seed << "</failure>\n";
      }
      cases << "    </testcase>\n";
    }
    s << "  <testsuite name=\"" << escapeMarkup(report.names[w]) << "\" tests=\"" << n
      << "\" failures=\"" << f << "\" skipped=\"" << k << "\" time=\"" << t << "\">\n"
      << cases.str() << "  </testsuite>\n";
  }
  s << "</testsuites>\n";
  return s.str();
}

std::string reportPageHead(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
         escapeMarkup(title) +
         "</title>\n<style>\n"
         "body{font:14px/1.45 system-ui,sans-serif;color:#1d2330;margin:24px auto;max-width:1100px;"
         "padding:0 16px}\n"
         "table{border-collapse:collapse;margin:12px 0}th,td{padding:4px 10px;border-bottom:1px "
         "solid #e3e6eb;text-align:right}\n"
         "th{background:#f4f5f7}td.name,th.name{text-align:left}code{font-size:12px}\n"
         ".pass{color:#2e8b57}.fail{color:#c0392b}.note{color:#5c6577}\n</style>\n</head>\n"
         "<body>\n";
}

std::string batchReportHtml(const BatchReport& report, const std::map<int, std::string>& replays,
                            int replayLimit) {
  const auto e = [](const std::string& text) { return escapeMarkup(text); };
  std::vector<const BatchRun*> failures;
  for (const BatchRun& r : report.runs)
    if (!asExpected(r.summary)) failures.push_back(&r);
  const int expected = static_cast<int>(
      shardRuns(report.totalRuns, report.options.shardIndex, report.options.shardCount).size());
  std::ostringstream s;
  s << reportPageHead("COSMOS batch — " + std::to_string(report.runs.size()) + " runs");
  s << "<h1>COSMOS batch</h1>\n<p id=\"batch-summary\">" << report.runs.size() << " runs";
  if (static_cast<int>(report.runs.size()) < expected)
    s << " of " << expected << " (" << expected - static_cast<int>(report.runs.size())
      << " missing)";
  s << ", " << report.runs.size() - failures.size() << " as expected, " << failures.size()
    << " not — <b class=\"" << (failures.empty() ? "pass\">passed" : "fail\">failed") << "</b>. "
    << report.options.seeds << " seeds per world from " << report.options.firstSeed
    << ", controller "
    << (report.options.controller.empty() ? std::string("each world's")
                                          : e(report.options.controller))
    << ", shard " << report.options.shardIndex << "/" << report.options.shardCount << ", wall "
    << fixed(report.wallTime, 2) << " s.</p>\n";

  s << "<table id=\"worlds\">\n<tr><th class=\"name\">world</th><th>runs</th><th>as "
       "expected</th><th>rate</th><th>collisions (runs)</th><th>clearance p5 [m]</th><th>"
       "clearance p50 [m]</th><th>time to goal p50 [s]</th><th>time to goal p95 [s]</th>"
       "<th class=\"name\">file</th></tr>\n";
  for (std::size_t w = 0; w < report.names.size(); ++w) {
    const WorldStats st = worldStats(report, w);
    s << "<tr><td class=\"name\">" << e(report.names[w])
      << (st.expectFail ? " <span class=\"note\">(expected to fail)</span>" : "") << "</td><td>"
      << st.runs << "</td><td>" << st.passed << "</td><td class=\""
      << (st.passed == st.runs ? "pass" : "fail") << "\">"
      << (st.runs > 0 ? fixed(100.0 * st.passed / st.runs, 1) + " %" : std::string("-"))
      << "</td><td>" << st.collisions << " (" << st.collided << ")</td><td>"
      << percentileText(st.clearance, 5, 4) << "</td><td>" << percentileText(st.clearance, 50, 4)
      << "</td><td>" << percentileText(st.timeToGoal, 50, 3) << "</td><td>"
      << percentileText(st.timeToGoal, 95, 3) << "</td><td class=\"name\"><code>"
      << e(report.options.worlds[w]) << "</code></td></tr>\n";
  }
  s << "</table>\n<p class=\"note\">Percentiles are nearest-rank over the world's runs; clearance "
       "is the smallest link–obstacle distance of a run, capped at its query range.</p>\n";

  s << "<h2>Failures</h2>\n";
  if (failures.empty()) {
    s << "<p id=\"failures\">Every run finished as its world expects.</p>\n";
  } else {
    if (static_cast<int>(failures.size()) > replayLimit)
      s << "<p class=\"note\" id=\"replay-limit\">Replay pages were written for the first "
        << replayLimit << " of the " << failures.size()
        << " failures; the others can be replayed with the command shown and <code>--html "
           "OUT.html</code>.</p>\n";
    s << "<table id=\"failures\">\n<tr><th class=\"name\">world</th><th>seed</th><th "
         "class=\"name\">why</th><th>min clearance [m]</th><th>collisions</th><th "
         "class=\"name\">replay</th><th class=\"name\">reproduce</th></tr>\n";
    for (const BatchRun* r : failures) {
      const auto link = replays.find(r->index);
      s << "<tr><td class=\"name\">" << e(report.names[r->world]) << "</td><td>" << r->seed
        << "</td><td class=\"name\">" << e(failureReason(r->summary)) << "</td><td>"
        << fixed(r->summary.value("min_clearance", 0.0), 4) << "</td><td>"
        << r->summary.value("collisions", 0) << "</td><td class=\"name\">";
      if (link != replays.end())
        s << "<a class=\"replay\" href=\"" << e(link->second) << "\">replay</a>";
      else
        s << "<span class=\"note\">—</span>";
      s << "</td><td class=\"name\"><code>" << e(reproduceCommand(report, *r))
        << "</code></td></tr>\n";
    }
    s << "</table>\n";
  }
  s << "</body>\n</html>\n";
  return s.str();
}

}  // namespace cosmos
