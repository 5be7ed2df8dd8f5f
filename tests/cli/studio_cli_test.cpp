// `handshape studio` as a user starts it: a lexicon that cannot be opened
// and a port that is taken are one-line errors with exit code 1. Serving is
// covered by tests/browser (the page) and tests/unit/studio (the API).
#include "handshape/lexicon/lexicon.h"
#include "handshape/studio/studio_server.h"

#include <gtest/gtest.h>

#include "support/run_command.h"
#include "support/temp_dir.h"
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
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

// Bound beyond loopback, the studio warns (plain HTTP; no admin yet) and
// requires sign-in: accounts replace the access token (docs/studio.md,
// "Security").
TEST(CliStudio, BeyondLoopbackItWarnsAndRequiresSignIn) {
  testing::TempDir dir;
  // `exec` makes the shell's pid, printed first, the studio's.
  const std::string command = "echo $$; exec " + kCli + " studio --host 0.0.0.0 --port 0 " +
                              "--no-seed --db " + shellQuote(dir.file("a.sqlite")) + " 2>" +
                              shellQuote(dir.file("err"));
  FILE* out = ::popen(command.c_str(), "r");
  ASSERT_NE(out, nullptr);
  char line[4096];
  ASSERT_NE(std::fgets(line, sizeof line, out), nullptr);
  const int pid = std::atoi(line);
  ASSERT_NE(std::fgets(line, sizeof line, out), nullptr) << "the studio printed nothing";
  const std::string banner = line;
  ::kill(pid, SIGTERM);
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

}  // namespace
}  // namespace handshape
