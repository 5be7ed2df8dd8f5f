#pragma once
// The generated parts of docs/handshapes.md: the inventory table, the ASL-LEX
// coverage and the SLPAA agreement table. `handshape report` prints them and
// a test checks that the document holds exactly what the code generates, so
// the document cannot drift from the data.

#include "handshape/core/result.h"
#include "handshape/library/handshape_library.h"
#include "handshape/library/validity.h"
#include "handshape/model/hand_model.h"

#include <string>
#include <string_view>
#include <vector>

namespace handshape {

/// How much of ASL-LEX 2.0 the library's ASL-LEX codes cover (asl_lex.h).
struct AslLexCoverage {
  int covered_signs = 0;
  int total_signs = 0;
  int covered_codes = 0;
  int total_codes = 0;
  std::vector<std::string> missing_codes;  ///< most used first
  /// Codes an entry names that ASL-LEX does not have (a typo in the data).
  std::vector<std::string> unknown_codes;
  double fraction() const {
    return total_signs ? static_cast<double>(covered_signs) / total_signs : 0.0;
  }
};
AslLexCoverage aslLexCoverage(const HandshapeLibrary& library);

/// Agreement with SLPAA over the entries that have a transcription.
struct AgreementSummary {
  int entries = 0;          ///< entries compared
  int entries_in_full = 0;  ///< entries agreeing on every feature
  int features = 0;         ///< features compared (13 per entry)
  int features_agreed = 0;
  int thumb_agreed = 0;   ///< of `entries` thumb comparisons
  int joints_agreed = 0;  ///< of 12 × `entries` finger joints
};

/// The generated sections, each a Markdown fragment.
struct LibraryReport {
  std::string inventory;  ///< every entry: id, group, names, contacts
  std::string coverage;   ///< the ASL-LEX coverage figure and the missing codes
  std::string agreement;  ///< the SLPAA agreement table and every explanation
  AslLexCoverage aslLex;
  AgreementSummary summary;
};
LibraryReport libraryReport(const HandModel& model, const HandshapeLibrary& library,
                            const CheckSettings& settings = {});

/// The section names, in document order: "inventory", "coverage", "agreement".
std::vector<std::string_view> reportSectionNames();
const std::string& reportSection(const LibraryReport& report, std::string_view section);

/// Replaces each "<!-- BEGIN GENERATED: name -->" ... "<!-- END GENERATED:
/// name -->" block of `document` with the report's section. Errors name a
/// missing or unterminated marker.
Result<std::string> updateGeneratedSections(std::string_view document, const LibraryReport& report);
/// The text between one section's markers, or an error.
Result<std::string> generatedSection(std::string_view document, std::string_view section);

}  // namespace handshape
