// `handshape studio` as a user starts it: a lexicon that cannot be opened
// and a port that is taken are one-line errors with exit code 1. Serving is
// covered by tests/browser (the page) and tests/unit/studio (the API).
#include "handshape/lexicon/lexicon.h"
#include "handshape/studio/studio_server.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_command.h"
#include "support/temp_dir.h"
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <httplib.h>
#include <iterator>
#include <string>

namespace handshape {
namespace {

using testing::runCommand;
using testing::shellQuote;

const std::string kCli = HANDSHAPE_CLI;

TEST(CliStudio, ALexiconThatCannotBeOpenedIsAnError) {
  testing::TempDir dir;
  const auto missing = runCommand(kCli + " studio --port 0 --db " +
                                  shellQuote(dir.file("no/such/dir/lexicon.sqlite")));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("Error loading"), std::string::npos) << missing.err;
  const std::string garbage = dir.file("garbage.sqlite");
  std::ofstream(garbage) << "not a database, but long enough to look like a file header....\n";
  const auto bad = runCommand(kCli + " studio --port 0 --db " + shellQuote(garbage));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("not a lexicon"), std::string::npos) << bad.err;
}

TEST(CliStudio, ATakenPortIsAnError) {
  testing::TempDir dir;
  Lexicon lexicon = Lexicon::open({.path = dir.file("a.sqlite")}).value();
  StudioServer holder(lexicon, {.port = 0});
  ASSERT_TRUE(holder.start().ok());
  const auto r = runCommand(kCli + " studio --db " + shellQuote(dir.file("b.sqlite")) + " --port " +
                            std::to_string(holder.port()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("cannot listen on 127.0.0.1:" + std::to_string(holder.port())),
            std::string::npos)
      << r.err;
  // A port out of range is bad usage (CLI11's validation error), not bad input.
  const auto usage = runCommand(kCli + " studio --port 70000");
  EXPECT_NE(usage.exit_code, 0);
  EXPECT_NE(usage.exit_code, 1);
  EXPECT_NE(usage.err.find("70000"), std::string::npos) << usage.err;
}

// `handshape studio ARGS` started through a shell whose pid, printed first,
// is the studio's (`exec`), its standard error sent to `stderr_to`; the
// first line the studio prints is its banner. A field left empty or zero
// means that step failed.
struct StudioProcess {
  FILE* out = nullptr;
  int pid = 0;
  std::string banner;
};
StudioProcess launchStudio(const std::string& args, const std::string& stderr_to) {
  StudioProcess p;
  const std::string command = "echo $$; exec " + kCli + " studio " + args + " 2>" + stderr_to;
  p.out = ::popen(command.c_str(), "r");
  if (p.out == nullptr) return p;
  char line[4096];
  if (std::fgets(line, sizeof line, p.out) == nullptr) return p;
  p.pid = std::atoi(line);
  if (std::fgets(line, sizeof line, p.out) != nullptr) p.banner = line;
  return p;
}

// Bound beyond loopback, the studio warns (plain HTTP; no admin yet) and
// requires sign-in: accounts replace the access token (docs/studio.md,
// "Security").
TEST(CliStudio, BeyondLoopbackItWarnsAndRequiresSignIn) {
  testing::TempDir dir;
  const StudioProcess studio =
      launchStudio("--host 0.0.0.0 --port 0 --no-seed --db " + shellQuote(dir.file("a.sqlite")),
                   shellQuote(dir.file("err")));
  ASSERT_NE(studio.out, nullptr);
  ASSERT_GT(studio.pid, 0);
  ASSERT_FALSE(studio.banner.empty()) << "the studio printed nothing";
  FILE* out = studio.out;
  const std::string& banner = studio.banner;
  char line[4096];
  ::kill(studio.pid, SIGTERM);
  EXPECT_NE(banner.find("listening on 0.0.0.0:"), std::string::npos) << banner;
  EXPECT_NE(banner.find("sign-in required"), std::string::npos) << banner;
  EXPECT_EQ(banner.find("?token="), std::string::npos) << banner;
  std::string all = banner;
  while (std::fgets(line, sizeof line, out) != nullptr) all += line;
  EXPECT_EQ(::pclose(out), 0) << "a clean stop on SIGTERM: " << all;
  std::ifstream err_file(dir.file("err"));
  const std::string err((std::istreambuf_iterator<char>(err_file)), {});
  EXPECT_NE(err.find("warning: the studio listens on 0.0.0.0"), std::string::npos) << err;
  EXPECT_NE(err.find("HTTPS"), std::string::npos) << err;
  EXPECT_NE(err.find("has no admin yet"), std::string::npos) << err;
}

// The Spell box's frames (POST /api/spell, the hook in
// apps/handshape/studio_commands.cpp) carry each frame's orientation and the
// wrist's position, so the page plays H turned, and J and Z with their
// movements (docs/animation.md, "J and Z"; docs/studio.md, "Spell").
TEST(CliStudio, SpelledFramesCarryTheOrientationAndThePath) {
  testing::TempDir dir;
  const StudioProcess studio =
      launchStudio("--port 0 --no-seed --db " + shellQuote(dir.file("a.sqlite")), "/dev/null");
  ASSERT_NE(studio.out, nullptr);
  ASSERT_GT(studio.pid, 0);
  ASSERT_FALSE(studio.banner.empty()) << "the studio printed nothing";
  FILE* out = studio.out;
  const std::string& banner = studio.banner;
  const int pid = studio.pid;
  char line[4096];
  const std::size_t at = banner.find("127.0.0.1:");
  ASSERT_NE(at, std::string::npos) << banner;
  const int port = std::atoi(banner.c_str() + at + 10);
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(60, 0);
  const httplib::Result r =
      client.Post("/api/spell", R"({"text": "hj", "letters_per_second": 4})", "application/json");
  ::kill(pid, SIGTERM);
  while (std::fgets(line, sizeof line, out) != nullptr) {
  }
  ::pclose(out);
  ASSERT_TRUE(r) << "no answer";
  ASSERT_EQ(r->status, 200) << r->body;
  const nlohmann::json j = nlohmann::json::parse(r->body);
  const auto& frames = j.at("frames");
  const auto& orientations = j.at("orientations");
  const auto& positions = j.at("positions");
  ASSERT_GT(frames.size(), 30u);
  ASSERT_EQ(orientations.size(), frames.size());
  ASSERT_EQ(positions.size(), frames.size());
  const double fps = j.at("fps").get<double>();
  const auto& h = j.at("letters").at(0);
  const auto mid = static_cast<std::size_t>(
      std::lround((h.at("hold_start").get<double>() + h.at("hold_end").get<double>()) / 2 * fps));
  // H held: U pointing to the signer's left (+X), the wrist at the origin.
  const auto& o = orientations.at(mid);
  ASSERT_EQ(o.size(), 9u);
  constexpr double kEps = 1e-9;
  EXPECT_NEAR(o[0].get<double>(), 1, kEps);
  EXPECT_NEAR(o[1].get<double>(), 0, kEps);
  EXPECT_NEAR(o[2].get<double>(), 0, kEps);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(positions.at(mid)[k].get<double>(), 0, kEps);
  // J: the wrist travels (down) and the forearm supinates.
  double travel = 0, rotation = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const auto& p = positions[f];
    travel =
        std::max(travel, std::hypot(p[0].get<double>(), p[1].get<double>(), p[2].get<double>()));
    rotation = std::min(rotation, orientations[f][8].get<double>());
  }
  EXPECT_GT(travel, 20) << "mm";
  EXPECT_LT(rotation, -45) << "degrees of forearm rotation (supination)";
}

}  // namespace
}  // namespace handshape
