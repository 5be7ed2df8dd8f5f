#pragma once
// The lexicon's storage backends, private to the lexicon (docs/studio.md,
// "Backends").
//
// Lexicon (lexicon.cpp) owns the rules: what a valid sign is, what a revise,
// a delete or a restore appends, when a save conflicts. A LexiconStore only
// stores and reads rows, and gives Lexicon a write transaction in which "read
// the sign's latest revision, then append the next one" cannot interleave with
// another writer of that sign. Two implementations: SQLite (one file, one
// connection, BEGIN IMMEDIATE) and PostgreSQL (a connection pool, the sign's
// row locked FOR UPDATE). Keeping the rules out of the backends is what makes
// them behave the same; the lexicon test suite runs against both.

#include "handshape/lexicon/lexicon.h"

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace handshape::lexicon_detail {

/// Success (nullopt) or why an operation failed.
using LexiconStatus = std::optional<LexiconError>;

/// A row's columns as the backend has them, for decodeRevision. Columns are
/// in the order of kRevisionColumns.
class RowView {
 public:
  virtual ~RowView() = default;
  virtual bool isNull(int column) const = 0;
  /// The value if the column holds an integer (a boolean reads as 0 or 1).
  virtual std::optional<std::int64_t> integer(int column) const = 0;
  /// The value if the column holds text.
  virtual std::optional<std::string> text(int column) const = 0;
};

/// The columns every backend selects for a revision, in this order; from
/// notation_hamnosys on, migration 4's notation (RevisionNotation).
inline constexpr const char* kRevisionColumns =
    "id, sign_id, number, created_at, transcriber, gloss, notes, deleted, dominant, "
    "non_dominant, end_shape, restored_from, notation_hamnosys, notation_sigml, notation_base, "
    "notation_thumb, notation_finger_shape, notation_selected, notation_flexion, notation_spread, "
    "notation_thumb_position, notation_thumb_contact, notation_handconfig, "
    "notation_non_dominant_hamnosys, notation_non_dominant_sigml";
inline constexpr int kRevisionColumnCount = 25;

/// The notation columns in RevisionNotation's order, and a revision's values
/// for them as text (booleans "0"/"1"): what insertRevision writes.
inline constexpr std::array<const char*, 11> kNotationColumns = {
    "notation_hamnosys",       "notation_sigml",         "notation_base",      "notation_thumb",
    "notation_finger_shape",   "notation_selected",      "notation_flexion",   "notation_spread",
    "notation_thumb_position", "notation_thumb_contact", "notation_handconfig"};
std::array<std::string, 11> notationValues(const RevisionNotation& n);
/// Sets a revision's notation and its non-dominant hand's text from its
/// content (the one rule, revisionNotation).
void setNotation(Revision& r);

/// One equality of a notation search: a column of kNotationColumns and the
/// text it must hold.
struct NotationFilter {
  std::string column;
  std::string value;
};

/// Decodes and validates one revision row; a broken column is a CorruptRow
/// error "lexicon <where>: revisions row <id>, column <name>: <what>".
LexiconResult<Revision> decodeRevision(const RowView& row, const std::string& where);

bool isValidUtf8(std::string_view text);

/// A statement parameter or result cell in text form; nullopt is SQL NULL.
using SqlParam = std::optional<std::string>;
using SqlRow = std::vector<std::optional<std::string>>;

/// What a write transaction can do. Valid only inside LexiconStore::write.
class StoreWriter {
 public:
  virtual ~StoreWriter() = default;
  /// The sign's latest revision (NotFound without the sign). Until the
  /// transaction ends no other writer can append to this sign.
  virtual LexiconResult<Revision> latestForUpdate(std::int64_t sign_id) = 0;
  virtual LexiconResult<Revision> revision(std::int64_t sign_id, int number) = 0;
  /// A new sign; with `id`, that id (copies into an empty lexicon keep ids).
  virtual LexiconResult<std::int64_t> insertSign(const std::string& created_at,
                                                 std::optional<std::int64_t> id) = 0;
  /// Appends a revision exactly as given (sign_id, number, created_at set).
  virtual LexiconStatus insertRevision(const Revision& r) = 0;
};

/// The body of a write: nullopt commits, an error rolls back. A backend may
/// run it more than once (PostgreSQL retries a serialization failure), so it
/// must only assign to what it captures, never accumulate.
using WriteWork = std::function<LexiconStatus(StoreWriter&)>;

class LexiconStore {
 public:
  virtual ~LexiconStore() = default;
  /// Runs `work` in one transaction: it lands whole or not at all.
  virtual LexiconStatus write(const WriteWork& work) = 0;

  virtual LexiconResult<Revision> latest(std::int64_t sign_id) = 0;
  virtual LexiconResult<Revision> revision(std::int64_t sign_id, int number) = 0;
  /// Oldest first; empty when there is no such sign.
  virtual LexiconResult<std::vector<Revision>> history(std::int64_t sign_id) = 0;
  /// Current revisions whose folded gloss contains `key`, prefix matches
  /// first, then by folded gloss (byte order), then by sign id.
  virtual LexiconResult<std::vector<Revision>> findByGlossKey(const std::string& key,
                                                              bool include_deleted, int limit,
                                                              int offset) = 0;
  /// Current revisions whose columns equal every filter's value, by sign id.
  virtual LexiconResult<std::vector<Revision>> findByNotation(
      const std::vector<NotationFilter>& filters, bool include_deleted, int limit, int offset) = 0;
  /// Current, not deleted revisions by sign id.
  virtual LexiconResult<std::vector<Revision>> currentSigns() = 0;
  virtual LexiconResult<std::int64_t> signCount() = 0;
  /// Every revision by sign id, then number, read in one snapshot.
  virtual LexiconResult<std::vector<Revision>> allRevisions() = 0;

  /// One statement of the accounts' tables (accounts.cpp), written once for
  /// both backends: parameters ?1, ?2, ... (PostgreSQL's $1, $2, ...) bound
  /// as text, every column read back as text (NULL as nullopt). A unique key
  /// violation is a Conflict naming `what`. Runs in its own transaction.
  virtual LexiconResult<std::vector<SqlRow>> query(const std::string& sql,
                                                   const std::vector<SqlParam>& params,
                                                   const std::string& what) = 0;
};

struct StoreOptions {
  bool create = true;                ///< create and migrate a new lexicon; false: it must exist
  int busy_timeout_ms = 5000;        ///< how long a writer waits for another (or for a connection)
  int pool_size = 8;                 ///< PostgreSQL: connections at most
  int statement_timeout_ms = 30000;  ///< PostgreSQL: statement_timeout; 0: no limit
};

LexiconResult<std::unique_ptr<LexiconStore>> openSqliteStore(const std::string& path,
                                                             const StoreOptions& options);
LexiconResult<std::unique_ptr<LexiconStore>> openPostgresStore(const std::string& conninfo,
                                                               const StoreOptions& options);

}  // namespace handshape::lexicon_detail
