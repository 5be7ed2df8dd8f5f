// The built-in library's data: every entry valid, every pair distinct, the
// minimal pairs apart, the ASL-LEX coverage, and docs/handshapes.md in step.
#include "handshape/core/file_io.h"
#include "handshape/library/asl_lex.h"
#include "handshape/library/library_report.h"
#include "handshape/library/validity.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

namespace handshape {
namespace {

const HandModel& model() { return HandModel::standard(); }
const HandshapeLibrary& lib() { return HandshapeLibrary::builtin(); }

std::vector<std::string> entryIds() {
  std::vector<std::string> ids;
  for (const LibraryEntry& e : lib().entries()) ids.push_back(e.id);
  return ids;
}

class EveryEntry : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryEntry, PassesTheCheck) {
  const LibraryEntry* e = lib().findId(GetParam());
  ASSERT_NE(e, nullptr);
  const ValidityReport r = checkEntry(model(), lib(), *e);
  EXPECT_TRUE(r.inRange());
  for (const CheckedCollision& c : r.collisions)
    EXPECT_TRUE(c.ok()) << name(c.collision.a) << " / " << name(c.collision.b) << " "
                        << c.collision.depth_mm << " mm";
  for (const CheckedContact& c : r.contacts)
    EXPECT_TRUE(c.measure.holds())
        << siteName(c.contact.a) << " – " << siteName(c.contact.b) << ": gap " << c.measure.gap_mm;
  for (const NearEntry& n : r.too_close)
    EXPECT_TRUE(n.shares_handshape) << "within the threshold of " << n.entry->id;
  EXPECT_TRUE(r.unexplained.empty()) << "unexplained SLPAA difference: " << r.unexplained.front();
  EXPECT_TRUE(r.stale_reasons.empty()) << "stale SLPAA reason: " << r.stale_reasons.front();
  EXPECT_FALSE(e->description.empty());
}

TEST_P(EveryEntry, NamesItsInventoriesAndHasATranscriptionForItsSlpaaName) {
  const LibraryEntry* e = lib().findId(GetParam());
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(!e->nameIn(Inventory::Slpaa).empty(), e->slpaa.has_value())
      << "an SLPAA name and an SLPAA transcription go together";
  for (const EntryName& n : e->names) EXPECT_NE(n.bentConvention(), "");
}

INSTANTIATE_TEST_SUITE_P(Library, EveryEntry, ::testing::ValuesIn(entryIds()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(LibraryData, NoTwoEntriesAreCloserThanTheThresholdUnlessDeclared) {
  const auto& entries = lib().entries();
  int pairs = 0;
  for (std::size_t i = 0; i < entries.size(); ++i)
    for (std::size_t j = i + 1; j < entries.size(); ++j) {
      const LibraryEntry &a = entries[i], &b = entries[j];
      const HandshapeDistance d =
          handshapeDistance(model(), a.handshape.controls, b.handshape.controls);
      const bool declared =
          a.same_handshape_as == b.id || b.same_handshape_as == a.id ||
          (!a.same_handshape_as.empty() && a.same_handshape_as == b.same_handshape_as);
      ++pairs;
      if (declared) {
        EXPECT_EQ(d.max_mm, 0.0) << a.id << " / " << b.id;
        EXPECT_FALSE((a.movement + a.orientation + b.movement + b.orientation).empty());
      } else {
        EXPECT_GE(d.max_mm, kDistinctMaxLandmarkMm)
            << a.id << " / " << b.id << " differ most at " << kLandmarkNames[index(d.farthest)];
      }
    }
  EXPECT_EQ(pairs, static_cast<int>(entries.size() * (entries.size() - 1) / 2));
}

TEST(LibraryData, TheMinimalPairsStayApart) {
  // docs/handshape-reference.md §1.2 and docs/handshapes.md: thumb-only differences among the
  // fists, K / V, U / R / V, O / C / flat O; F and 9 are one entry.
  const std::vector<std::vector<std::string>> groups = {{"a", "s", "t", "n", "m", "e"},
                                                        {"k", "v"},
                                                        {"u", "r", "v"},
                                                        {"o", "c", "flat_o"},
                                                        {"a", "10"},
                                                        {"1", "d"},
                                                        {"w", "6"},
                                                        {"f", "open_f"},
                                                        {"baby_o", "open_baby_o"}};
  for (const auto& group : groups)
    for (std::size_t i = 0; i < group.size(); ++i)
      for (std::size_t j = i + 1; j < group.size(); ++j) {
        const LibraryEntry* a = lib().resolve(group[i]).value();
        const LibraryEntry* b = lib().resolve(group[j]).value();
        ASSERT_NE(a, b) << group[i] << " and " << group[j] << " must be different entries";
        EXPECT_GE(handshapeDistance(model(), a->handshape.controls, b->handshape.controls).max_mm,
                  kDistinctMaxLandmarkMm)
            << group[i] << " / " << group[j];
      }
  EXPECT_EQ(lib().resolve("F").value(), lib().resolve("9").value());
  // H differs from U only by orientation, declared in the data.
  EXPECT_EQ(lib().resolve("H").value()->same_handshape_as, "u");
  EXPECT_FALSE(lib().resolve("H").value()->orientation.empty());
}

TEST(LibraryData, CoversNinetyPercentOfAslLexWithAtLeastFortyCodes) {
  const AslLexCoverage c = aslLexCoverage(lib());
  EXPECT_EQ(c.total_signs, 2723);
  EXPECT_EQ(c.total_codes, 58);
  EXPECT_TRUE(c.unknown_codes.empty()) << c.unknown_codes.front();
  EXPECT_GE(c.fraction(), 0.90);
  EXPECT_GE(c.covered_codes, 40);
}

TEST(LibraryData, DocsHoldTheGeneratedTables) {
  const char* source = std::getenv("HANDSHAPE_SOURCE_DIR");
  ASSERT_NE(source, nullptr) << "tests run with HANDSHAPE_SOURCE_DIR (tests/CMakeLists.txt)";
  const Result<std::string> doc = readTextFile(std::string(source) + "/docs/handshapes.md");
  ASSERT_TRUE(doc.ok()) << doc.error();
  const LibraryReport report = libraryReport(model(), lib());
  for (std::string_view section : reportSectionNames()) {
    const Result<std::string> text = generatedSection(doc.value(), section);
    ASSERT_TRUE(text.ok()) << text.error();
    EXPECT_EQ(text.value(), reportSection(report, section))
        << "docs/handshapes.md is out of date: run `handshape report --update docs/handshapes.md`";
  }
}

}  // namespace
}  // namespace handshape
