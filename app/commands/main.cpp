// The cosmos command line. Exit codes: 0 success, 1 a run that failed its criteria, 2 bad input.
#include <unistd.h>
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>

#include "app/commands/batch_command.hpp"
#include "app/commands/benchmark_command.hpp"
#include "app/commands/compare_command.hpp"
#include "app/commands/constrained_command.hpp"
#include "app/commands/dynamics_command.hpp"
#include "app/commands/identify_command.hpp"
#include "app/commands/run_command.hpp"
#include "app/output/atomic_file.hpp"
#include "app/output/format.hpp"
#include "app/output/json_file.hpp"
#include "app/output/replay.hpp"
#include "app/world/world.hpp"
#include "core/error.hpp"
#include "core/joint_drives.hpp"
#include "core/urdf.hpp"

namespace {

// --armature: a joint-drives preset name (core/joint_drives.hpp) or a JSON file holding a list of
// one reflected rotor inertia per joint [kg·m²]; empty keeps the URDF's (none).
void setArmature(cosmos::Model& model, const std::string& spec) {
  if (spec.empty()) return;
  cosmos::VectorX armature;
  if (const auto drives = cosmos::jointDrivesPreset(spec)) {
    armature = drives->armature;
  } else {
    const nlohmann::json list = cosmos::readJsonFile(spec);
    if (!list.is_array()) throw cosmos::LoadError(spec, 0, "", "expected a JSON list of numbers");
    armature.resize(static_cast<int>(list.size()));
    for (std::size_t k = 0; k < list.size(); ++k) {
      if (!list[k].is_number() || !(list[k].get<double>() >= 0.0))
        throw cosmos::LoadError(spec, 0, "[" + std::to_string(k) + "]",
                                "expected a number ≥ 0 [kg·m²]");
      armature[static_cast<int>(k)] = list[k].get<double>();
    }
  }
  if (armature.size() != model.nv) {
    throw cosmos::LoadError(spec, 0, "--armature",
                            "expected " + std::to_string(model.nv) +
                                " values (one per joint), got " + std::to_string(armature.size()));
  }
  model.armature = armature;
}

int runDynamics(const std::string& urdf, const std::string& statesFile, const std::string& frame,
                const std::string& out, bool floating, bool generalized,
                const std::string& armature) {
  cosmos::UrdfOptions options;
  options.floatingBase = floating;
  cosmos::Model model = cosmos::loadUrdf(urdf, options);
  setArmature(model, armature);
  for (const std::string& w : model.warnings) std::cerr << "warning: " << w << "\n";
  const nlohmann::json report = cosmos::dynamicsReport(
      model, frame, cosmos::readJsonFile(statesFile), statesFile, generalized);
  const std::string text = cosmos::jsonText(report, 2) + "\n";
  if (out.empty()) {
    std::cout << text;
  } else {
    cosmos::writeFileAtomically(out, text);
  }
  return 0;
}

int runCompare(cosmos::CompareOptions options, const std::string& json,
               const std::string& armature) {
  cosmos::Model model = cosmos::loadUrdf(options.robot);
  setArmature(model, armature);  // the rotors are the robot's: the controller's model has them too
  if (options.controlModel) setArmature(*options.controlModel, armature);
  if (model.frameIndex(options.frame) < 0) {
    throw cosmos::LoadError(options.robot, 0, "--frame", "no frame named '" + options.frame + "'");
  }
  if (options.home.size() == 0 && model.nq != 7) {
    throw cosmos::LoadError(options.robot, 0, "",
                            "compare needs a 7-DOF arm (the benchmark posture is the Panda's)");
  }
  const bool tty = isatty(fileno(stderr)) != 0;
  const cosmos::CompareReport report =
      cosmos::runComparison(model, options, [tty](int done, int total) {
        if (tty) {
          std::cerr << "\r" << done << "/" << total << " runs" << std::flush;
          if (done == total) std::cerr << "\n";
        } else if (done == total || done % 24 == 0) {
          std::cerr << done << "/" << total << " runs\n";
        }
      });
  std::cout << cosmos::formatComparison(report, options);
  if (!json.empty()) {
    cosmos::writeFileAtomically(
        json, cosmos::jsonText(cosmos::comparisonJson(report, options), 2) + "\n");
  }
  return 0;
}

int runBenchmarkMbm(const cosmos::MbmBenchmarkOptions& options, const std::string& report) {
  const bool tty = isatty(fileno(stderr)) != 0;
  const cosmos::MbmBenchmarkReport result =
      cosmos::runMbmBenchmark(options, [tty](int done, int total) {
        if (tty) {
          std::cerr << "\r" << done << "/" << total << " problems" << std::flush;
          if (done == total) std::cerr << "\n";
        } else if (done == total || done % 100 == 0) {
          std::cerr << done << "/" << total << " problems\n";
        }
      });
  std::cout << cosmos::formatMbmReport(result, options);
  if (!report.empty())
    cosmos::writeFileAtomically(report,
                                cosmos::jsonText(cosmos::mbmReportJson(result, options), 2) + "\n");
  return 0;
}

int runConstrained(const cosmos::ConstrainedStudyOptions& options, const std::string& json,
                   const std::string& html) {
  if (!html.empty()) cosmos::checkReplayPagePath(html + "/FA.html", "--html");
  const cosmos::Model model = cosmos::loadUrdf(options.robot);
  const cosmos::ConstrainedStudy study = cosmos::runConstrainedStudy(model, options);
  std::cout << cosmos::formatConstrainedStudy(study);
  if (!html.empty()) {
    for (const std::string& page : cosmos::writeConstrainedReplays(model, study, options, html))
      std::cout << "replay page " << page << "\n";
  }
  if (!json.empty()) {
    cosmos::writeFileAtomically(
        json, cosmos::jsonText(cosmos::constrainedStudyJson(study, options), 2) + "\n");
  }
  return 0;
}

// Every problem of every file, one `file:line:column: message` per line on stderr; exit 2 if any.
// Warnings (`file:line:column: warning: …`) go to stderr too and leave the exit code 0.
int runValidate(const std::vector<std::string>& files) {
  int bad = 0;
  for (const std::string& file : files) {
    try {
      const cosmos::WorldSpec world = cosmos::loadWorld(file);
      std::cout << file << ": ok (" << world.robot.urdf << ", " << world.obstacles.size()
                << " obstacles, "
                << (world.trajectory ? std::string("a trajectory")
                                     : std::to_string(world.goals.size()) + " goals")
                << ")\n";
      for (const cosmos::Problem& w : world.warnings) std::cerr << w.format() << "\n";
    } catch (const cosmos::WorldError& e) {
      ++bad;
      for (const cosmos::Problem& p : e.problems()) std::cerr << p.format() << "\n";
    } catch (const cosmos::LoadError& e) {
      ++bad;
      std::cerr << e.what() << "\n";
    }
  }
  if (bad > 0) {
    std::cerr << bad << " of " << files.size() << " world files have problems\n";
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"COSMOS: operational-space control of robot arms among obstacles"};
  app.option_defaults()->always_capture_default();  // every --help shows the defaults
  app.require_subcommand(1);

  std::string urdf, states, frame, out, armature;
  bool floating = false;
  CLI::App* dynamics = app.add_subcommand(
      "dynamics", "Joint- and operational-space dynamics of a robot at given states, as JSON");
  dynamics->add_option("robot", urdf, "Robot URDF file")->required();
  dynamics->add_option("--states", states, "STATES.json: {\"states\": [{q, qd, qdd, tau}, ...]}")
      ->required();
  dynamics->add_option("--frame", frame, "Operational frame (default: the last link frame)");
  dynamics->add_option("--out", out, "Write the report here instead of standard output");
  dynamics->add_flag("--floating-base", floating, "Add a free-flying base at the root link");
  bool generalized = false;
  dynamics->add_flag("--generalized", generalized,
                     "Add the generalized Jacobian Jstar and inertia Hstar (floating base)");
  const std::string armatureHelp =
      "Reflected rotor inertia per joint: a preset (puma560) or a JSON list file [kg·m²]";
  dynamics->add_option("--armature", armature, armatureHelp);

  cosmos::CompareOptions compareOptions;
  compareOptions.robot = std::string(COSMOS_WORLDS_DIR) + "/robots/panda.urdf";
  std::string compareJson;
  bool cosmos1987 = false;
  CLI::App* compare = app.add_subcommand(
      "compare",
      "Nakanishi et al. 2008 §6: nine tasks × eight operational-space laws, in simulation");
  compare->add_option("--robot", compareOptions.robot, "7-DOF arm URDF (default: bundled Panda)");
  compare->add_option("--frame", compareOptions.frame, "Operational frame");
  compare
      ->add_option("--model-error", compareOptions.modelError,
                   "s: controller-model masses, COMs, inertias scaled by factors in [1-s, 1+s]")
      ->check(CLI::Range(0.0, 0.99));
  compare->add_option("--seeds", compareOptions.seeds, "Seeds of the model error (RMS = mean)")
      ->check(CLI::PositiveNumber);
  compare->add_option("--json", compareJson, "Write the tables as JSON");
  compareOptions.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  compare->add_option("--jobs", compareOptions.jobs, "Worker threads (default: all cores)")
      ->check(CLI::PositiveNumber);
  compare->add_flag("--cosmos1987", cosmos1987, "225 Hz servo, 100 Hz coefficients (khatib §7)");
  std::string compareArmature;
  compare->add_option("--armature", compareArmature, armatureHelp);
  std::string compareModel;
  compare->add_option("--model", compareModel,
                      "The controllers' URDF (e.g. from cosmos identify); the plant keeps --robot");
  compare
      ->add_option("--actuator-bandwidth", compareOptions.actuatorBandwidth,
                   "HZ: first-order lag of the plant's actuators (0: none)")
      ->check(CLI::NonNegativeNumber);
  compare
      ->add_option("--torque-noise", compareOptions.torqueNoise,
                   "NM: std-dev of the noise on the applied torque")
      ->check(CLI::NonNegativeNumber);
  compare
      ->add_option("--sensor-noise", compareOptions.noiseQ,
                   "RAD: std-dev of the measured joint angles")
      ->check(CLI::NonNegativeNumber);
  compare
      ->add_option("--velocity-noise", compareOptions.noiseV,
                   "RAD/S: std-dev of the measured joint velocities")
      ->check(CLI::NonNegativeNumber);
  compare
      ->add_option("--delay", compareOptions.delay,
                   "S: measurement delay, rounded to physics steps")
      ->check(CLI::NonNegativeNumber);

  cosmos::MbmBenchmarkOptions mbmOptions;
  mbmOptions.robot = std::string(COSMOS_WORLDS_DIR) + "/robots/panda_hand.urdf";
  std::string mbmReport;
  CLI::App* benchmark = app.add_subcommand("benchmark", "Benchmarks on public problem sets");
  benchmark->require_subcommand(1);
  CLI::App* mbm = benchmark->add_subcommand(
      "mbm",
      "MotionBenchMaker problems: OMPL plan success and planning time per family, and closed-loop "
      "execution (planner intermediate goals + FIRAS + khatib on the simulated Panda)");
  mbm->add_option("dir", mbmOptions.dir,
                  "Folder of MotionBenchMaker problems: FAMILY.json files (format "
                  "mbm-neutral-json/1); index.json, validity.json and panda_spheres.json optional "
                  "(absent: the folder's family files, validity computed, the Panda SRDF's "
                  "self-collision pairs; the report says so)")
      ->required();
  mbm->add_option("--family", mbmOptions.family, "Only this family");
  mbm->add_option("--limit", mbmOptions.limit, "First N problems of each family (0: all)")
      ->check(CLI::NonNegativeNumber);
  mbm->add_option("--jobs", mbmOptions.jobs, "Worker threads (plans do not depend on them)")
      ->check(CLI::PositiveNumber);
  mbm->add_option("--report", mbmReport, "Write the results as JSON");
  mbm->add_option("--robot", mbmOptions.robot, "Panda with hand URDF (default: bundled)");
  mbm->add_option("--planner", mbmOptions.planner.algorithm, "OMPL geometric planner");
  mbm->add_option("--time-limit", mbmOptions.planner.timeLimit, "Planning time limit [s]");
  mbm->add_option("--clearance", mbmOptions.planner.clearance, "Planning clearance [m]");
  mbm->add_option("--resolution", mbmOptions.planner.resolution, "Motion check step [rad]");
  mbm->add_option("--range", mbmOptions.planner.range, "Planner range [rad] (0: OMPL default)");
  mbm->add_option("--seed", mbmOptions.planner.seed, "OMPL seed (0: time-based)");
  mbm->add_option("--verify", mbmOptions.planner.verifyResolution,
                  "Verify every path at this resolution near obstacles [rad] (0: no verification)");
  mbm->add_option("--recheck", mbmOptions.recheckResolution,
                  "Re-check every path at this resolution [rad] (0: no re-check)");
  bool planOnly = false;
  mbm->add_flag("--plan-only", planOnly, "Plan only: no closed-loop execution");
  mbm->add_option("--duration", mbmOptions.duration,
                  "Closed loop: simulated time allowed per problem [s]")
      ->check(CLI::PositiveNumber);
  mbm->add_option("--model-error", mbmOptions.modelError,
                  "Closed loop: the controller's masses, COMs, inertias scaled by factors in "
                  "[1-s, 1+s] (robot.model_error)")
      ->check(CLI::Range(0.0, 0.99));
  CLI::Option* payloadOption =
      mbm->add_option("--payload", mbmOptions.payload,
                      "Closed loop: a point mass [kg] at the hand's operational point "
                      "(robot.payload), known to the controller unless --payload-unknown")
          ->check(CLI::NonNegativeNumber);
  mbm->add_flag("--payload-unknown", mbmOptions.payloadUnknown,
                "Closed loop: the controller's model lacks the --payload")
      ->needs(payloadOption);
  std::string closedLoopPlanner = "always";
  mbm->add_option("--closed-loop-planner", closedLoopPlanner,
                  "Closed loop: plan 'auto' (when the straight route is blocked, or after a "
                  "stall) or 'always'")
      ->check(CLI::IsMember({"auto", "always"}));
  mbm->add_option("--closed-loop-clearance", mbmOptions.closedLoopClearance,
                  "Closed loop: planning clearance [m] (0 when start or goal is closer)")
      ->check(CLI::NonNegativeNumber);
  mbm->add_option("--html", mbmOptions.html,
                  "Write the replay page of every closed-loop failure (not reached, collided, "
                  "stalled, no plan) as DIR/FAMILY_N.html, recorded as it ran, and DIR/index.html "
                  "listing them with their reasons")
      ->type_name("DIR");
  mbm->add_option("--export-worlds", mbmOptions.exportWorlds,
                  "Write every selected problem (--family, --limit) as a world file "
                  "DIR/FAMILY_N.yaml that cosmos run executes with this closed loop (robot, "
                  "obstacles, start, goal, planner, fields, duration, success criteria); one "
                  "that cosmos validate refuses (a goal outside the URDF's limits) is listed, not "
                  "written")
      ->type_name("DIR");

  std::vector<std::string> validateFiles;
  CLI::App* validate = app.add_subcommand(
      "validate",
      "Check world files without running them: every problem as file:line:column: message "
      "(exit 2 if any)");
  validate->add_option("worlds", validateFiles, "WORLD.yaml files")->required();

  cosmos::RunArguments runArgs;
  std::uint64_t runSeed = 0;
  CLI::App* run = app.add_subcommand(
      "run",
      "Run one world: print a summary; exit 0 if its success criteria hold, 1 if not, 2 for bad "
      "input");
  run->add_option("world", runArgs.world, "WORLD.yaml")->required();
  CLI::Option* seedOption = run->add_option("--seed", runSeed, "Seed of the run")
                                ->default_str("the world's simulation.seed");
  run->add_option("--controller", runArgs.controller,
                  "Control law instead of the world's: khatib or a nakanishi law");
  run->add_option("--out", runArgs.out,
                  "Record every sample: FILE.json (run file) or FILE.csv (+ FILE.pairs.csv, "
                  "FILE.events.csv)");
  run->add_option("--summary", runArgs.summary, "Write the summary as JSON");
  run->add_option("--html", runArgs.html,
                  "Write the replay page OUT.html: one self-contained file (3-D view, plots, "
                  "events) that opens in a browser from disk");
  run->add_flag("--quiet", runArgs.quiet, "Print nothing (exit code and files only)");

  std::string exportRun, exportFormat = "csv", exportOut;
  CLI::App* exportCommand = app.add_subcommand(
      "export", "Convert a run file (cosmos run --out RUN.json) to CSV or JSON, losslessly");
  exportCommand->add_option("run", exportRun, "RUN.json")->required();
  exportCommand->add_option("--format", exportFormat, "csv or json")
      ->check(CLI::IsMember({"csv", "json"}));
  exportCommand->add_option("--out", exportOut,
                            "Output file (default: RUN.csv, or RUN.export.json)");

  std::string replayRun, replayHtml;
  CLI::App* replay = app.add_subcommand(
      "replay",
      "Write the replay page of a run file as one self-contained HTML file (3-D view, plots, "
      "events); exit 2 for a file that is not a run or whose robot is missing");
  replay->add_option("run", replayRun, "RUN.json, written by cosmos run WORLD.yaml --out RUN.json")
      ->required();
  replay
      ->add_option("--html", replayHtml,
                   "The page to write, OUT.html; its URDF and map paths are read as the run saw "
                   "them")
      ->required();

  cosmos::BatchArguments batchArgs;
  batchArgs.options.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  CLI::App* batch = app.add_subcommand(
      "batch",
      "Run every world × seed in parallel; table, JSON report (resumable), JUnit XML, CSV, HTML; "
      "exit 0 only if every run finished as its world expects");
  batch->add_option("worlds", batchArgs.options.worlds, "WORLD.yaml files")->required();
  batch->add_option("--seeds", batchArgs.options.seeds, "Seeds per world")
      ->check(CLI::PositiveNumber);
  batch->add_option("--first-seed", batchArgs.options.firstSeed,
                    "First seed: seeds first … first + seeds − 1");
  batch->add_option("--jobs", batchArgs.options.jobs, "Worker threads (default: all cores)")
      ->check(CLI::PositiveNumber);
  batch->add_option("--shard", batchArgs.shard,
                    "K/N: run only the runs i with i mod N = K (0 ≤ K < N), for array jobs");
  batch->add_option("--controller", batchArgs.options.controller,
                    "Control law instead of each world's");
  batch->add_option("--report", batchArgs.report,
                    "Write the report here (JSON); an existing report of the same batch is "
                    "resumed");
  batch->add_option("--junit", batchArgs.junit, "Write JUnit XML (one test case per run)");
  batch->add_option("--csv-dir", batchArgs.options.csvDir,
                    "Write every run's trajectory as CSV here, and runs.csv");
  batch->add_option("--html", batchArgs.html,
                    "Write an HTML report (the per-world table and the failures), each failure "
                    "linked to its replay page in REPORT.replays/ (the first 20 failures)");
  batch->add_flag("--quiet", batchArgs.quiet, "No progress and no table");

  std::vector<std::string> mergeFiles;
  std::string mergeOut, mergeJunit;
  CLI::App* merge = app.add_subcommand(
      "merge", "Combine the shard reports of one batch; exit 0 if complete and all as expected");
  merge->add_option("reports", mergeFiles, "REPORT.json files of the shards")->required();
  merge->add_option("--report", mergeOut, "Write the merged report here");
  merge->add_option("--junit", mergeJunit, "Write the merged JUnit XML here");

  cosmos::IdentifyOptions identifyOptions;
  std::string identifyOut, identifyReport;
  CLI::App* identify =
      app.add_subcommand("identify",
                         "Physically consistent inertial and friction parameters from a log or a "
                         "simulated excitation (nakanishi Appendix B), written as a URDF");
  identify->add_option("robot", identifyOptions.robot, "Robot URDF (the prior)")->required();
  CLI::Option* identifyData = identify->add_option(
      "--data", identifyOptions.data, "LOG.csv: t, q, [qd,] tau per row (doc/IDENTIFY.md)");
  identify
      ->add_option("--excite", identifyOptions.excite,
                   "Instead of a log: SECONDS of simulated Fourier excitation of the URDF")
      ->check(CLI::PositiveNumber)
      ->excludes(identifyData);
  identify->add_option("--noise", identifyOptions.noise, "Simulated torque noise sigma [N·m]")
      ->check(CLI::NonNegativeNumber);
  identify->add_option("--rate", identifyOptions.rate, "Simulated sampling rate [Hz]")
      ->check(CLI::PositiveNumber);
  identify->add_option("--cutoff", identifyOptions.cutoff, "Log low-pass cutoff [Hz], 0 = none")
      ->check(CLI::NonNegativeNumber);
  identify
      ->add_option("--prior-error", identifyOptions.priorError,
                   "s: with --excite, start from the URDF's inertias scaled in [1-s, 1+s]")
      ->check(CLI::Range(0.0, 0.99));
  identify->add_option("--seed", identifyOptions.seed, "Excitation, noise and prior draws");
  identify->add_flag("--coulomb", identifyOptions.columns.coulomb, "Identify Coulomb friction");
  identify->add_flag("--armature", identifyOptions.columns.armature, "Identify rotor inertias");
  identify->add_option("--out", identifyOut, "MODEL.urdf: the identified model")->required();
  identify->add_option("--report", identifyReport, "R.json: OLS against projected");

  cosmos::ConstrainedStudyOptions constrainedOptions;
  constrainedOptions.robot = std::string(COSMOS_WORLDS_DIR) + "/robots/planar3.urdf";
  std::string constrainedJson;
  CLI::App* constrained = app.add_subcommand(
      "constrained", "The constrained, underactuated 3-DOF arm study of mistry §IV (5 laws)");
  constrained->add_option("--robot", constrainedOptions.robot, "URDF of the planar 3-DOF arm");
  constrained->add_option("--json", constrainedJson, "Write the results here (JSON)");
  std::string constrainedHtml;
  constrained->add_option("--html", constrainedHtml,
                          "DIR: write the replay page of each law's run, DIR/FA.html … UAPN.html");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (*dynamics) return runDynamics(urdf, states, frame, out, floating, generalized, armature);
    if (*identify) {
      if (identifyOptions.data.empty() && identifyOptions.excite <= 0.0) {
        throw cosmos::LoadError("", 0, "identify", "give --data LOG.csv or --excite SECONDS");
      }
      return cosmos::runIdentifyCommand(identifyOptions, identifyOut, identifyReport);
    }
    if (*validate) return runValidate(validateFiles);
    if (*run) {
      if (*seedOption) runArgs.seed = runSeed;
      return cosmos::runWorld(runArgs);
    }
    if (*batch) return cosmos::runBatchCommand(batchArgs);
    if (*merge) return cosmos::runMergeCommand(mergeFiles, mergeOut, mergeJunit);
    if (*exportCommand) return cosmos::runExport(exportRun, exportFormat, exportOut);
    if (*replay) return cosmos::runReplay(replayRun, replayHtml);
    if (*compare) {
      if (cosmos1987) compareOptions.rates = cosmos::RateOptions::cosmos1987();
      if (!compareModel.empty()) compareOptions.controlModel = cosmos::loadUrdf(compareModel);
      return runCompare(compareOptions, compareJson, compareArmature);
    }
    if (*constrained) return runConstrained(constrainedOptions, constrainedJson, constrainedHtml);
    if (*mbm) {
      mbmOptions.closedLoop = !planOnly;
      mbmOptions.closedLoopPlanner =
          closedLoopPlanner == "always" ? cosmos::PlannerMode::Always : cosmos::PlannerMode::Auto;
      return runBenchmarkMbm(mbmOptions, mbmReport);
    }
  } catch (const cosmos::WorldError& e) {
    for (const cosmos::Problem& p : e.problems()) std::cerr << p.format() << "\n";
    return 2;
  } catch (const cosmos::LoadError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
