// The handshape library's commands, run as a user would (docs/cli.md).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_command.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace handshape {
namespace {

using testing::runCommand;
using testing::shellQuote;

const std::string kCli = HANDSHAPE_CLI;
const std::string kData = HANDSHAPE_LIBRARY_DATA_DIR;

int lineCount(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// A scratch directory removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/handshape-library-cli-XXXXXX";
    path_ = ::mkdtemp(tmpl);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = (path_ / name).string();
    std::ofstream(p) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

TEST(LibraryCli, ListShowsIdsAndNamesAndFiltersByInventory) {
  const auto all = runCommand(kCli + " list");
  ASSERT_EQ(all.exit_code, 0) << all.err;
  EXPECT_GE(lineCount(all.out), 70);
  EXPECT_NE(all.out.find("letter:D  asl-lex:d  common:round D"), std::string::npos) << all.out;
  EXPECT_NE(all.out.find("slpaa:D  common:folded D"), std::string::npos) << all.out;
  const auto lex = runCommand(kCli + " list --inventory asl-lex --json --compact");
  ASSERT_EQ(lex.exit_code, 0) << lex.err;
  const auto rows = nlohmann::json::parse(lex.out);
  for (const auto& row : rows) {
    ASSERT_FALSE(row["names"].empty());
    for (const auto& n : row["names"]) {
      EXPECT_EQ(n["inventory"], "asl-lex");
      EXPECT_EQ(n["convention"], "asl-lex");
    }
    EXPECT_NE(row["id"], "j");  // J has no ASL-LEX code
  }
  EXPECT_NE(runCommand(kCli + " list --inventory klingon").exit_code, 0);
}

TEST(LibraryCli, ShowResolvesNamesAcrossInventoriesIgnoringCase) {
  const auto d = runCommand(kCli + " show d");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  for (const char* name : {"D", "asl-lex:d", "LETTER:d"})
    EXPECT_EQ(runCommand(kCli + " show " + shellQuote(name)).out, d.out) << name;
  const auto j = nlohmann::json::parse(d.out);
  EXPECT_EQ(j["format"], "handshape/1");
  EXPECT_EQ(j["name"], "D");
  const auto entry = nlohmann::json::parse(runCommand(kCli + " show d --entry").out);
  EXPECT_EQ(entry["contacts"][0]["a"], "thumb.tip");
}

// J and Z are made by a movement: `show` prints it as a sequence that reads
// back (no library needed: its keys are inline), with a root trajectory.
TEST(LibraryCli, ShowJAndZPrintsTheirMovement) {
  for (const char* letter : {"j", "Z"}) {
    const auto r = runCommand(kCli + " show " + letter);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto seq = nlohmann::json::parse(r.out);
    EXPECT_EQ(seq["format"], "handshape-sequence/1") << letter;
    ASSERT_GE(seq["keys"].size(), 4u);
    EXPECT_TRUE(seq["keys"][1].contains("position"));
    EXPECT_TRUE(seq["keys"][1]["handshape"].contains("orientation"));
  }
  const auto entry = nlohmann::json::parse(runCommand(kCli + " show j --entry").out);
  EXPECT_EQ(entry["same_handshape_as"], "i");
}

TEST(LibraryCli, UnknownNamesGetSuggestionsOnOneLine) {
  const auto r = runCommand(kCli + " show bent_vv");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("Error: unknown handshape 'bent_vv'; did you mean: bent_v", 0), 0u)
      << r.err;
  const auto pose = runCommand(kCli + " pose --shape xyz");
  EXPECT_EQ(pose.exit_code, 1);
  EXPECT_NE(pose.err.find("unknown handshape 'xyz'; did you mean:"), std::string::npos) << pose.err;
}

TEST(LibraryCli, PoseShapeEqualsPosingTheShownFile) {
  const auto by_name = runCommand(kCli + " pose --shape asl-lex:flat_b --compact");
  ASSERT_EQ(by_name.exit_code, 0) << by_name.err;
  const auto shown = runCommand(kCli + " show flat_b");
  const auto by_file = runCommand(kCli + " pose - --compact", shown.out);
  EXPECT_EQ(nlohmann::json::parse(by_name.out)["landmarks"],
            nlohmann::json::parse(by_file.out)["landmarks"]);
}

// H is U turned sideways, P is K pointing down, Q is G pointing down: the
// same hand-relative landmarks, an orientation that differs as the letters do.
TEST(LibraryCli, PoseGivesTheLettersThatDifferOnlyByOrientationTheirOwn) {
  auto pose = [](const std::string& shape) {
    const auto r = runCommand(kCli + " pose --shape " + shape + " --compact");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  auto direction = [](const nlohmann::json& o, const char* key) {
    return std::array<double, 3>{o[key][0].get<double>(), o[key][1].get<double>(),
                                 o[key][2].get<double>()};
  };
  auto angleDeg = [](std::array<double, 3> a, std::array<double, 3> b) {
    const double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    return std::acos(std::clamp(dot, -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
  };
  const nlohmann::json u = pose("u"), h = pose("h");
  EXPECT_EQ(u["landmarks"], h["landmarks"]);
  EXPECT_EQ(u["orientation"]["fingers_name"], "up");
  EXPECT_EQ(u["orientation"]["palm_name"], "forward");
  EXPECT_EQ(h["orientation"]["fingers_name"], "left");
  EXPECT_EQ(h["orientation"]["palm_name"], "back");
  EXPECT_NEAR(
      angleDeg(direction(u["orientation"], "fingers"), direction(h["orientation"], "fingers")),
      90.0, 1e-9);
  const nlohmann::json k = pose("k"), p = pose("p");
  EXPECT_EQ(k["landmarks"], p["landmarks"]);
  EXPECT_EQ(p["orientation"]["fingers_name"], "down-forward");
  EXPECT_NEAR(
      angleDeg(direction(k["orientation"], "fingers"), direction(p["orientation"], "fingers")),
      135.0, 1e-9);
  const nlohmann::json g = pose("g"), q = pose("q");
  EXPECT_EQ(g["landmarks"], q["landmarks"]);
  EXPECT_EQ(q["orientation"]["palm_name"], "down");
  // The index of G and Q points out of the palm: forward in G, down in Q.
  EXPECT_EQ(g["orientation"]["palm_name"], "forward");
}

TEST(LibraryCli, CheckPassesEveryEntryAndFailsAnInvalidHandshape) {
  const auto all = runCommand(kCli + " check --all");
  EXPECT_EQ(all.exit_code, 0) << all.out;
  EXPECT_NE(all.out.find(" valid\n"), std::string::npos);
  EXPECT_EQ(all.out.find("INVALID"), std::string::npos) << all.out;

  TempDir dir;
  // The neutral hand: the thumb lies inside the index (model-spec §3.2).
  const std::string neutral = dir.write("neutral.json", R"({"format": "handshape/1"})");
  const auto bad = runCommand(kCli + " check " + shellQuote(neutral));
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_NE(bad.out.find("FAIL no interpenetration"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("thumb.proximal / index.proximal"), std::string::npos) << bad.out;
  const auto json = runCommand(kCli + " check --json " + shellQuote(neutral));
  EXPECT_EQ(json.exit_code, 3);
  EXPECT_FALSE(nlohmann::json::parse(json.out)["rules"]["no_interpenetration"].get<bool>());

  // A library handshape saved to a file is valid, and recognised as that entry.
  const std::string d = dir.write("d.json", runCommand(kCli + " show d").out);
  const auto same = runCommand(kCli + " check " + shellQuote(d));
  EXPECT_EQ(same.exit_code, 0) << same.out;
  EXPECT_NE(same.out.find("nearest d: 0.0 mm"), std::string::npos) << same.out;
}

TEST(LibraryCli, CheckReportsALibraryFileErrorNamingTheFile) {
  TempDir dir;
  const std::string bad =
      dir.write("bad.json", R"({"format": "handshape-library/1", "group": "x", "entries": [
        {"id": "q2", "names": [{"inventory": "letter", "name": "Q"}], "description": "x",
         "contacts": [{"a": "thumb.tipp", "b": "index.tip"}], "handshape": {}}]})");
  const auto r = runCommand(kCli + " check " + shellQuote(bad));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("Error loading " + bad + ": entries[0]: entry 'q2'.contacts[0].a", 0), 0u)
      << r.err;
  // --library with the same file fails the same way.
  EXPECT_EQ(runCommand(kCli + " list --library " + shellQuote(bad)).exit_code, 1);
}

TEST(LibraryCli, SolveMeetsAContactAndReportsTheChanges) {
  TempDir dir;
  // D's fingers with a thumb that misses the middle fingertip.
  const std::string start = dir.write("d.json", R"({"format": "handshape/1", "name": "my D",
      "thumb": {"spread": 35, "bend": 90, "mcp": 20, "ip": 20},
      "middle": {"bend": 45, "hook": 50}, "ring": {"bend": 90, "hook": 100},
      "pinky": {"bend": 90, "hook": 100}})");
  const auto r =
      runCommand(kCli + " solve " + shellQuote(start) + " --contact thumb.tip:middle.tip");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("my D: solved"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("thumb.spread: 35.0 →"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("holds    thumb.tip – middle.tip"), std::string::npos) << r.err;
  const auto solved = nlohmann::json::parse(r.out);
  EXPECT_EQ(solved["name"], "my D");
  EXPECT_NE(solved["thumb"]["spread"].get<double>(), 35.0);

  // A contact that cannot be met exits 3.
  const auto fail = runCommand(kCli + " solve " + shellQuote(start) +
                               " --contact thumb.tip:pinky.tip --free thumb --restarts 1");
  EXPECT_EQ(fail.exit_code, 3);
  EXPECT_NE(fail.err.find("NOT SOLVED"), std::string::npos) << fail.err;
  EXPECT_EQ(runCommand(kCli + " solve " + shellQuote(start)).exit_code, 1);  // no contact given
  EXPECT_EQ(runCommand(kCli + " solve " + shellQuote(start) + " --contact a:b").exit_code, 1);
}

TEST(LibraryCli, SolveInPlaceRewritesALibraryFileThatThenChecksValid) {
  TempDir dir;
  std::ifstream in(kData + "/alphabet.json");
  auto file = nlohmann::ordered_json::parse(in);
  for (auto& e : file["entries"])
    if (e["id"] == "o") e["handshape"]["thumb"]["bend"] = 60.0;  // the O no longer closes
  const std::string path = dir.write("alphabet.json", file.dump(1));
  // Z shares the handshape of 1 (numbers.json): a library needs all three files.
  const std::string library = " --library " + shellQuote(path) + " --library " +
                              shellQuote(kData + "/numbers.json") + " --library " +
                              shellQuote(kData + "/phonological.json");
  EXPECT_EQ(runCommand(kCli + " check o" + library).exit_code, 3);
  const auto r = runCommand(kCli + " solve " + shellQuote(path) + " --entry o --in-place");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("thumb.bend: 60.0 →"), std::string::npos) << r.err;
  EXPECT_EQ(runCommand(kCli + " check o" + library).exit_code, 0);
  // Solving again changes nothing.
  const auto again = runCommand(kCli + " solve " + shellQuote(path) + " --entry o");
  EXPECT_NE(again.err.find("no control changed"), std::string::npos) << again.err;
  // The alphabet alone does not load: its error names the missing entry.
  const auto alone = runCommand(kCli + " list --library " + shellQuote(path));
  EXPECT_EQ(alone.exit_code, 1);
  EXPECT_NE(alone.err.find("same_handshape_as names no entry ('1')"), std::string::npos)
      << alone.err;
}

TEST(LibraryCli, ReportPrintsTheGeneratedSections) {
  const auto r = runCommand(kCli + " report");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* s : {"inventory", "coverage", "agreement"})
    EXPECT_NE(r.out.find(std::string("<!-- BEGIN GENERATED: ") + s + " -->"), std::string::npos);
  EXPECT_NE(r.out.find("of 2723 signs"), std::string::npos);
}

TEST(LibraryCli, EveryLibraryCommandHasHelp) {
  for (const char* cmd : {"list", "show", "check", "solve", "report"}) {
    const auto r = runCommand(kCli + " " + cmd + " --help");
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << cmd;
  }
}

}  // namespace
}  // namespace handshape
