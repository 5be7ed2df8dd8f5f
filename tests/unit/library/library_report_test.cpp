// Generated sections of docs/handshapes.md (library/library_report.h).
#include "handshape/library/library_report.h"

#include <gtest/gtest.h>

namespace handshape {
namespace {

HandshapeLibrary tiny() {
  LibraryEntry one, b;
  one.id = "1";
  one.names = {{Inventory::AslLex, "1", ""}};
  b.id = "open_b";
  b.names = {{Inventory::AslLex, "open_b", ""}, {Inventory::AslLex, "not_a_code", ""}};
  b.handshape.controls.thumb.spread = 30;
  return HandshapeLibrary::create({one, b}).value();
}

TEST(AslLexCoverage, SumsTheSignCountsOfTheCodesNamed) {
  const AslLexCoverage c = aslLexCoverage(tiny());
  EXPECT_EQ(c.covered_signs, 273 + 234);  // handshape-reference §1.5
  EXPECT_EQ(c.covered_codes, 2);
  EXPECT_EQ(c.total_codes, 58);
  EXPECT_EQ(c.missing_codes.size(), 56u);
  EXPECT_EQ(c.missing_codes.front(), "s");  // the most used code left out (ties keep table order)
  EXPECT_EQ(c.unknown_codes, std::vector<std::string>{"not_a_code"});
}

TEST(LibraryReport, ReplacesOnlyTheMarkedSections) {
  const LibraryReport r = libraryReport(HandModel::standard(), tiny());
  std::string doc = "# Title\nkept\n";
  for (std::string_view s : reportSectionNames())
    doc += "<!-- BEGIN GENERATED: " + std::string(s) +
           " -->\nold\n<!-- END GENERATED: " + std::string(s) + " -->\nafter " + std::string(s) +
           "\n";
  const Result<std::string> updated = updateGeneratedSections(doc, r);
  ASSERT_TRUE(updated.ok()) << updated.error();
  EXPECT_NE(updated.value().find("# Title\nkept\n"), std::string::npos);
  EXPECT_EQ(updated.value().find("\nold\n"), std::string::npos);
  for (std::string_view s : reportSectionNames()) {
    EXPECT_EQ(generatedSection(updated.value(), s).value(), reportSection(r, s));
    EXPECT_NE(updated.value().find("after " + std::string(s)), std::string::npos);
  }
  EXPECT_NE(r.coverage.find("507 of 2723 signs"), std::string::npos) << r.coverage;
}

TEST(LibraryReport, MissingMarkersAreErrorsNamingThem) {
  const LibraryReport r = libraryReport(HandModel::standard(), tiny());
  const Result<std::string> none = updateGeneratedSections("no markers here", r);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().find("BEGIN GENERATED: inventory"), std::string::npos);
  const Result<std::string> open =
      generatedSection("<!-- BEGIN GENERATED: coverage -->\nunclosed", "coverage");
  EXPECT_FALSE(open.ok());
}

}  // namespace
}  // namespace handshape
