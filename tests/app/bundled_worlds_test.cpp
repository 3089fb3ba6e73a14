// Every bundled world (worlds/*.yaml), run end to end by the cosmos executable: its success
// criteria hold, or, for a world marked `expect: fail`, fail as it says — read from the summary
// JSON a user would read.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace {

struct Outcome {
  int exitCode = -1;
  nlohmann::json summary;
};

Outcome runWorld(const std::filesystem::path& world) {
  const std::filesystem::path summary = std::filesystem::temp_directory_path() /
                                        ("cosmos_bundled_" + world.stem().string() + ".json");
  const std::string cmd =
      std::string(COSMOS_EXE) + " run " + world.string() + " --quiet --summary " + summary.string();
  const int status = std::system(cmd.c_str());
  Outcome out;
  out.exitCode = WEXITSTATUS(status);
  std::ifstream in(summary);
  if (in) out.summary = nlohmann::json::parse(in);
  std::filesystem::remove(summary);
  return out;
}

std::vector<std::filesystem::path> bundledWorlds() {
  std::vector<std::filesystem::path> worlds;
  for (const auto& entry : std::filesystem::directory_iterator(COSMOS_WORLDS_DIR))
    if (entry.path().extension() == ".yaml") worlds.push_back(entry.path());
  std::sort(worlds.begin(), worlds.end());
  return worlds;
}

TEST(BundledWorlds, EveryWorldMeetsItsCriteriaOrFailsAsItSays) {
  const std::vector<std::filesystem::path> worlds = bundledWorlds();
  ASSERT_GE(worlds.size(), 5u);
  for (const std::filesystem::path& world : worlds) {
    const Outcome o = runWorld(world);
    ASSERT_FALSE(o.summary.is_null()) << world << ": no summary (exit " << o.exitCode << ")";
    EXPECT_TRUE(o.summary.at("as_expected").get<bool>()) << world;
    const bool expectPass = o.summary.at("expect").get<std::string>() == "pass";
    EXPECT_EQ(o.exitCode, expectPass ? 0 : 1) << world;
    EXPECT_EQ(o.summary.at("success").get<bool>(), expectPass) << world;
  }
}

TEST(BundledWorlds, PumaReachesAroundTheBoxWithClearance) {
  const Outcome o = runWorld(std::filesystem::path(COSMOS_WORLDS_DIR) / "puma_box.yaml");
  ASSERT_EQ(o.exitCode, 0);
  EXPECT_EQ(o.summary.at("reached").get<int>(), o.summary.at("goals").get<int>());
  EXPECT_EQ(o.summary.at("collisions").get<int>(), 0);
  EXPECT_GE(o.summary.at("min_clearance").get<double>(), 0.02);
}

TEST(BundledWorlds, PumaTrapStallsInTheLocalMinimumWithoutColliding) {
  const Outcome o = runWorld(std::filesystem::path(COSMOS_WORLDS_DIR) / "puma_trap.yaml");
  ASSERT_EQ(o.exitCode, 1);
  EXPECT_TRUE(o.summary.at("as_expected").get<bool>());
  EXPECT_EQ(o.summary.at("reached").get<int>(), 0);
  EXPECT_EQ(o.summary.at("collisions").get<int>(), 0);
}

}  // namespace
