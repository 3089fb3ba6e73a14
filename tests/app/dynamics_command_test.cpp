// `cosmos dynamics` end to end: the executable run on files, as a user would.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {

struct Result {
  int exitCode;
  std::string out;  // stdout and stderr together
};

Result run(const std::string& args) {
  const std::string cmd = std::string(COSMOS_EXE) + " dynamics " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe) != nullptr) out += buf.data();
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

class DynamicsCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = std::filesystem::temp_directory_path() /
          ("cosmos_dyn_" +
           std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::filesystem::path dir;
  const std::string puma = std::string(COSMOS_ROBOTS_DIR) + "/puma560.urdf";
};

TEST_F(DynamicsCommand, ReportsEveryQuantityAtFullPrecision) {
  const std::string states = write(
      "s.json",
      R"({"states": [{"q": [0, 0.7853981633974483, 3.141592653589793, 0, 0.7853981633974483, 0]}]})");
  const std::string out = (dir / "out.json").string();
  const Result r = run(puma + " --states " + states + " --frame flange --out " + out);
  ASSERT_EQ(r.exitCode, 0) << r.out;
  std::ifstream in(out);
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_EQ(report["robot"], "puma560");
  EXPECT_EQ(report["frame"], "flange");
  const auto& res = report["results"][0];
  for (const char* key : {"M", "g", "c", "rnea", "aba", "J", "Jdot_qd", "Lambda6", "Lambda3"}) {
    EXPECT_TRUE(res.contains(key)) << key;
  }
  EXPECT_EQ(res["M"].size(), 6u);
  EXPECT_EQ(res["J"].size(), 6u);
  EXPECT_EQ(res["J"][0].size(), 6u);
  EXPECT_EQ(res["Lambda3"].size(), 3u);
  EXPECT_NEAR(res["g"][1].get<double>(), 31.6399, 5e-5);
  // With q̇ = q̈ = 0, rnea is g and c is zero.
  EXPECT_DOUBLE_EQ(res["rnea"][1].get<double>(), res["g"][1].get<double>());
  EXPECT_EQ(res["c"][1].get<double>(), 0.0);
}

TEST_F(DynamicsCommand, ArmaturePresetReproducesCorkesInertiaWithRotors) {
  // Corke's inertia(qn) with the Puma560 motors: diag 3.6594 4.4137 0.9378 0.1925 0.1713 0.1941.
  const std::string states = write(
      "s.json",
      R"({"states": [{"q": [0, 0.7853981633974483, 3.141592653589793, 0, 0.7853981633974483, 0]}]})");
  for (const std::string& armature :
       {std::string("puma560"),
        write("a.json", "[0.784018, 2.32484, 0.576859, 0.190791, 0.170707, 0.194062]")}) {
    const std::string out = (dir / "out.json").string();
    const Result r = run(puma + " --states " + states + " --frame flange --armature " + armature +
                         " --out " + out);
    ASSERT_EQ(r.exitCode, 0) << r.out;
    std::ifstream in(out);
    const nlohmann::json M = nlohmann::json::parse(in)["results"][0]["M"];
    const double diag[6] = {3.6594, 4.4137, 0.9378, 0.1925, 0.1713, 0.1941};
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(M[k][k].get<double>(), diag[k], 1e-4) << armature;
  }
  const Result wrong =
      run(puma + " --states " + states + " --armature " + write("b.json", "[0.1, 0.2]"));
  EXPECT_EQ(wrong.exitCode, 2);
  EXPECT_NE(wrong.out.find("expected 6 values (one per joint), got 2"), std::string::npos)
      << wrong.out;
  const Result negative = run(puma + " --states " + states + " --armature " +
                              write("c.json", "[0.1, 0.2, -1, 0, 0, 0]"));
  EXPECT_EQ(negative.exitCode, 2);
  EXPECT_NE(negative.out.find("c.json: [2]: expected a number ≥ 0"), std::string::npos)
      << negative.out;
}

TEST_F(DynamicsCommand, WrongVectorSizeExitsTwoNamingTheEntry) {
  const std::string states = write("s.json", R"({"states": [{"q": [0, 0, 0]}]})");
  const Result r = run(puma + " --states " + states);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.out.find("states[0].q: expected an array of 6 numbers, got 3 entries"),
            std::string::npos)
      << r.out;
}

TEST_F(DynamicsCommand, UnknownFrameListsTheFrames) {
  const std::string states = write("s.json", R"({"states": [{"q": [0, 0, 0, 0, 0, 0]}]})");
  const Result r = run(puma + " --states " + states + " --frame hand");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.out.find("no frame named 'hand'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("flange"), std::string::npos) << r.out;
}

TEST_F(DynamicsCommand, MalformedJsonAndMissingRobot) {
  const std::string states = write("s.json", "{\"states\": [");
  EXPECT_EQ(run(puma + " --states " + states).exitCode, 2);
  const Result r = run((dir / "none.urdf").string() + " --states " + states);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.out.find("none.urdf: cannot open file"), std::string::npos) << r.out;
}

TEST_F(DynamicsCommand, FailedRunLeavesAnExistingOutputUntouched) {
  const std::string out = write("out.json", "previous");
  const std::string states = write("s.json", R"({"states": [{"q": [1]}]})");
  EXPECT_EQ(run(puma + " --states " + states + " --out " + out).exitCode, 2);
  std::ifstream in(out);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), "previous");
}

TEST_F(DynamicsCommand, FloatingBaseRobot) {
  std::string q = "[0.1, 0.2, 0.3, 1, 0, 0, 0";
  for (int k = 0; k < 18; ++k) q += ", 0.1";
  const std::string states = write("s.json", R"({"states": [{"q": )" + q + "]}]}");
  const Result r = run(std::string(COSMOS_ROBOTS_DIR) + "/space_robot.urdf --states " + states +
                       " --frame left_hand");
  ASSERT_EQ(r.exitCode, 0) << r.out;
  const nlohmann::json report = nlohmann::json::parse(r.out);
  EXPECT_EQ(report["results"][0]["M"].size(), 24u);
}

Eigen::MatrixXd matrixOf(const nlohmann::json& rows) {
  Eigen::MatrixXd m(rows.size(), rows[0].size());
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) m(r, c) = rows[r][c].get<double>();
  return m;
}

TEST_F(DynamicsCommand, GeneralizedJacobianAndInertiaOfAFloatingBase) {
  // Jstar = J_m − J_b H_b⁻¹ H_bm and Hstar = H_m − H_bmᵀ H_b⁻¹ H_bm from the file's own J and M
  // (abiko (5, 7)), to the printed round-trip precision.
  std::string q = "[0.1, 0.2, 0.3, 0.9, 0.1, -0.3, 0.2";
  for (int k = 0; k < 18; ++k) q += ", " + std::to_string(0.05 * k - 0.4);
  const std::string states = write("s.json", R"({"states": [{"q": )" + q + "]}]}");
  const Result r = run(std::string(COSMOS_ROBOTS_DIR) + "/space_robot.urdf --states " + states +
                       " --frame right_hand --generalized");
  ASSERT_EQ(r.exitCode, 0) << r.out;
  const nlohmann::json report = nlohmann::json::parse(r.out);
  const nlohmann::json& res = report["results"][0];
  const Eigen::MatrixXd J = matrixOf(res["J"]), M = matrixOf(res["M"]);
  const Eigen::MatrixXd Jstar = matrixOf(res["Jstar"]), Hstar = matrixOf(res["Hstar"]);
  ASSERT_EQ(Jstar.rows(), 6);
  ASSERT_EQ(Jstar.cols(), 18);
  ASSERT_EQ(Hstar.rows(), 18);
  ASSERT_EQ(Hstar.cols(), 18);
  const Eigen::MatrixXd HbInvHbm = M.topLeftCorner(6, 6).llt().solve(M.topRightCorner(6, 18));
  EXPECT_LT((Jstar - (J.rightCols(18) - J.leftCols(6) * HbInvHbm)).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::MatrixXd expected =
      M.bottomRightCorner(18, 18) - M.topRightCorner(6, 18).transpose() * HbInvHbm;
  EXPECT_LT((Hstar - expected).norm(), 1e-12 * expected.norm());
}

TEST_F(DynamicsCommand, GeneralizedNeedsAFloatingBase) {
  const std::string states = write("s.json", R"({"states": [{"q": [0, 0, 0, 0, 0, 0]}]})");
  const Result r = run(puma + " --states " + states + " --generalized");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.out.find("puma560.urdf: --generalized: the generalized Jacobian needs a floating "
                       "base, and the robot has none (hint: add --floating-base"),
            std::string::npos)
      << r.out;
  // The Panda with an added free-flying base: 6 × 7 and 7 × 7.
  const std::string panda = std::string(COSMOS_ROBOTS_DIR) + "/panda.urdf";
  const std::string floating =
      write("f.json", R"({"states": [{"q": [0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}]})");
  const Result ok = run(panda + " --states " + floating + " --floating-base --generalized");
  ASSERT_EQ(ok.exitCode, 0) << ok.out;
  const nlohmann::json report = nlohmann::json::parse(ok.out);
  EXPECT_EQ(report["results"][0]["Jstar"].size(), 6u);
  EXPECT_EQ(report["results"][0]["Jstar"][0].size(), 7u);
  EXPECT_EQ(report["results"][0]["Hstar"].size(), 7u);
}

}  // namespace
