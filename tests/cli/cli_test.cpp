// The `handshape` command line: outputs, exit codes and one-line errors.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_command.h"
#include <string>

namespace handshape {
namespace {

using testing::runCommand;
using testing::shellQuote;

const std::string kCli = HANDSHAPE_CLI;
const std::string kSample = std::string(HANDSHAPE_SAMPLES_DIR) + "/letter_d.json";

int lineCount(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(Cli, PosePrintsLandmarksJointsBodiesAndClamps) {
  const auto r = runCommand(kCli + " pose " + shellQuote(kSample));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["landmarks"].size(), 21u);
  EXPECT_EQ(j["bodies"].size(), 16u);
  EXPECT_TRUE(j["joints"].contains("middle.pip"));
  EXPECT_TRUE(j["clamped"].empty());
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(Cli, PoseReadsStandardInputAndReportsClamps) {
  const auto r = runCommand(kCli + " pose - --compact", R"({"index": {"hook": 999}})");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(lineCount(r.out), 1);
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["clamped"].size(), 1u);
  EXPECT_EQ(j["clamped"][0]["control"], "index.hook");
  EXPECT_EQ(j["clamped"][0]["used"], 120.0);
  EXPECT_NE(r.err.find("index.hook clamped"), std::string::npos) << r.err;
}

TEST(Cli, LeftHandOverrideMirrorsTheLandmarks) {
  const auto right = nlohmann::json::parse(runCommand(kCli + " pose " + shellQuote(kSample)).out);
  const auto left =
      nlohmann::json::parse(runCommand(kCli + " pose --hand left " + shellQuote(kSample)).out);
  EXPECT_EQ(left["hand"], "left");
  for (std::size_t l = 0; l < 21; ++l) {
    EXPECT_EQ(left["landmarks"][l][0], right["landmarks"][l][0]);
    EXPECT_EQ(left["landmarks"][l][1].get<double>(), -right["landmarks"][l][1].get<double>());
  }
}

TEST(Cli, BadInputExitsNonZeroWithOneLineNamingTheFileAndTheProblem) {
  const auto missing = runCommand(kCli + " pose /nonexistent/shape.json");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(lineCount(missing.err), 1) << missing.err;
  EXPECT_NE(missing.err.find("/nonexistent/shape.json"), std::string::npos) << missing.err;

  const auto unknown = runCommand(kCli + " pose -", R"({"index": {"bent": 3}})");
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_EQ(lineCount(unknown.err), 1) << unknown.err;
  EXPECT_NE(unknown.err.find("<stdin>"), std::string::npos) << unknown.err;
  EXPECT_NE(unknown.err.find("index.bent"), std::string::npos) << unknown.err;
  EXPECT_TRUE(unknown.out.empty());

  const auto truncated = runCommand(kCli + " pose -", R"({"index": )");
  EXPECT_EQ(truncated.exit_code, 1);
  EXPECT_NE(truncated.err.find("invalid JSON"), std::string::npos) << truncated.err;
}

TEST(Cli, ModelPrintsGeometryTwistsAndLimits) {
  const auto r = runCommand(kCli + " model");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["fingers"]["index"]["convergence_twist"].get<double>(), 0.0);
  EXPECT_EQ(j["limits"]["thumb.cmc.spread"][0], 10.0);
}

TEST(Cli, HandSizeScalesLengthsAndBreadth) {
  const auto base = nlohmann::json::parse(runCommand(kCli + " model --compact").out);
  const auto r = runCommand(kCli + " model --compact --hand-length 209 --hand-breadth 92.4");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto big = nlohmann::json::parse(r.out);
  EXPECT_NEAR(big["fingers"]["middle"]["proximal_length"].get<double>(),
              1.1 * base["fingers"]["middle"]["proximal_length"].get<double>(), 1e-9);
  EXPECT_NEAR(big["fingers"]["ring"]["width_dip"].get<double>(),
              1.1 * base["fingers"]["ring"]["width_dip"].get<double>(), 1e-9);
  const auto posed = runCommand(kCli + " pose --compact --hand-length 95 " + shellQuote(kSample));
  ASSERT_EQ(posed.exit_code, 0) << posed.err;
  const auto impossible = runCommand(kCli + " model --hand-breadth 5000");
  EXPECT_EQ(impossible.exit_code, 1);
  EXPECT_NE(impossible.err.find("convergence twist"), std::string::npos) << impossible.err;
  EXPECT_NE(runCommand(kCli + " model --hand-length -3").exit_code, 0);
}

TEST(Cli, EveryCommandHasHelp) {
  for (const char* cmd : {"", "pose", "model"}) {
    const auto r = runCommand(kCli + " " + cmd + " --help");
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << cmd << ": " << r.out;
  }
  const auto bad = runCommand(kCli + " pose --frobnicate");
  EXPECT_NE(bad.exit_code, 0);
  const auto none = runCommand(kCli);
  EXPECT_NE(none.exit_code, 0);
}

}  // namespace
}  // namespace handshape
