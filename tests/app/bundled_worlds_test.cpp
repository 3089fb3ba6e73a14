// Every bundled world, run end to end by the cosmos executable: its success criteria hold (or, for
// a world marked `expect: fail`, fail as stated), checked from the summary JSON a user would read.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct Outcome {
  int exitCode = -1;
  nlohmann::json summary;
};

Outcome runWorld(const std::string& world) {
  const std::filesystem::path summary =
      std::filesystem::temp_directory_path() / ("cosmos_bundled_" + world + ".json");
  const std::string cmd = std::string(COSMOS_EXE) + " run " + COSMOS_WORLDS_DIR + "/" + world +
                          ".yaml --quiet --summary " + summary.string();
  const int status = std::system(cmd.c_str());
  Outcome out;
  out.exitCode = WEXITSTATUS(status);
  std::ifstream in(summary);
  if (in) out.summary = nlohmann::json::parse(in);
  std::filesystem::remove(summary);
  return out;
}

TEST(BundledWorlds, PumaReachesAroundTheBoxWithClearance) {
  const Outcome o = runWorld("puma_box");
  ASSERT_EQ(o.exitCode, 0);
  EXPECT_TRUE(o.summary.at("success").get<bool>());
  EXPECT_EQ(o.summary.at("reached").get<int>(), 1);
  EXPECT_EQ(o.summary.at("collisions").get<int>(), 0);
  EXPECT_GE(o.summary.at("min_clearance").get<double>(), 0.02);
  EXPECT_LT(o.summary.at("time_to_goal").get<double>(), 6.0);
}

TEST(BundledWorlds, PumaTrapStopsInTheLocalMinimumAsExpected) {
  const Outcome o = runWorld("puma_trap");
  ASSERT_EQ(o.exitCode, 1);  // the criteria fail, as the world says they will
  EXPECT_FALSE(o.summary.at("success").get<bool>());
  EXPECT_TRUE(o.summary.at("as_expected").get<bool>());
  EXPECT_EQ(o.summary.at("reached").get<int>(), 0);
  EXPECT_EQ(o.summary.at("collisions").get<int>(), 0);  // trapped, not crashed
  EXPECT_GE(o.summary.at("min_clearance").get<double>(), 0.02);
}

}  // namespace
