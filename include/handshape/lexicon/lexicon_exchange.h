#pragma once
// Import and export of a whole lexicon (docs/studio.md, "Import and export").
//
// JSON, "handshape-lexicon/1": every sign with its whole history, each
// handshape as a "handshape/1" object:
//
//   {"format": "handshape-lexicon/1",
//    "signs": [{"id": 1, "revisions": [{"revision": 1, "created_at": "...",
//               "transcriber": "...", "gloss": "MOTHER", "notes": "",
//               "deleted": false, "restored_from": null,
//               "dominant": {"format": "handshape/1", ...},
//               "non_dominant": null, "end": null,
//               "notation": {"hamnosys": "...", "sigml": "hamfist ...", ...}},
//              ...]}, ...]}
//
// CSV (RFC 4180: comma-separated, fields with commas, quotes or line breaks
// quoted, quotes doubled, CRLF or LF): one row per revision, for spreadsheets,
// every control in its own column (the header is kLexiconCsvColumns()).
//
// Parsing checks everything before anything is written and reports every
// problem it finds (up to kMaxImportProblems), each naming where it is
// ("line 7, dominant.index.bend: expected a number, got 'abc'"). The signs are
// then written by Lexicon::importAll in one transaction.

#include "handshape/core/result.h"
#include "handshape/lexicon/lexicon.h"

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace handshape {

inline constexpr std::string_view kLexiconFormat = "handshape-lexicon/1";
inline constexpr int kMaxImportProblems = 50;

/// The export's signs as JSON / CSV text.
nlohmann::json lexiconToJson(const std::vector<SignHistory>& signs);
std::string lexiconToCsv(const std::vector<SignHistory>& signs);
/// One revision as JSON (the element of "revisions" above, plus "sign"),
/// with "notation": the dominant hand's RevisionNotation (read only: an
/// import recomputes it).
nlohmann::json revisionToJson(const Revision& revision);
nlohmann::json notationToJson(const RevisionNotation& notation);

/// A parse that failed: every problem found, one per entry.
struct ImportProblems {
  std::vector<std::string> problems;
  std::string summary() const;  ///< "N problem(s): first; second; ..."
};

/// Parses an export. On failure `problems` (if given) lists every problem and
/// the error is their summary.
Result<std::vector<SignHistory>> parseLexiconJson(std::string_view text,
                                                  ImportProblems* problems = nullptr);
Result<std::vector<SignHistory>> parseLexiconCsv(std::string_view text,
                                                 ImportProblems* problems = nullptr);

/// What copyLexicon moved.
struct LexiconCopyReport {
  int signs = 0;
  int revisions = 0;
};
/// Copies every sign with its whole history from one lexicon to another
/// (SQLite or PostgreSQL, either way), keeping sign ids, revision numbers,
/// times, transcribers, tombstones and restore links, in one transaction.
/// `to` must be empty. Afterwards both are exported and compared: a
/// difference is an error naming the first sign that differs.
LexiconResult<LexiconCopyReport> copyLexicon(const Lexicon& from, Lexicon& to);

/// The CSV header, in order: sign, revision, created_at, transcriber, gloss,
/// notes, deleted, restored_from, then for each of dominant, non_dominant and
/// end: <hand>.hand, <hand>.name, the 16 controls (<hand>.thumb.spread ...)
/// and <hand>.orientation; last the dominant hand's notation, notation.hamnosys
/// ... notation.handconfig, non_dominant.notation.hamnosys and .sigml
/// (exported; ignored on import, which recomputes them).
const std::vector<std::string>& lexiconCsvColumns();

/// RFC 4180 reader: the rows of `text` with the 1-based line each row starts
/// on. Errors (an unterminated quote, text after a closing quote) name the line.
struct CsvRow {
  int line = 0;
  std::vector<std::string> fields;
};
Result<std::vector<CsvRow>> parseCsv(std::string_view text);
/// One field, quoted when it needs to be.
std::string csvField(std::string_view value);

/// A text cell as exported: a spreadsheet runs a cell starting with = + - @
/// (or a tab or CR before them) as a formula (`=HYPERLINK(...)` in a note),
/// so such text, and text starting with the escape itself, gets a leading
/// apostrophe, which spreadsheets read as "this is text".
/// unescapeCsvText undoes it on import, so text round-trips exactly.
std::string escapeCsvText(std::string_view text);
std::string unescapeCsvText(std::string_view cell);

/// The signs of `incoming` that are already in the lexicon (`existing`): a
/// sign whose first revision has the same time, gloss, transcriber and
/// dominant handshape as an existing sign's, as after importing one file
/// twice. One message per such sign, naming both.
std::vector<std::string> alreadyImported(const std::vector<SignHistory>& existing,
                                         const std::vector<SignHistory>& incoming);

}  // namespace handshape
