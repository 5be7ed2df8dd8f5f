#include "migrations.h"

#include "handshape/lexicon/lexicon.h"

#include "lexicon_store.h"
#include "sqlite_util.h"
#include <array>
#include <optional>
#include <string>

namespace handshape::lexicon_detail {
namespace {

// Never edit a migration once it has shipped: files in the field are at its
// version. Add a new one instead.
constexpr std::array<const char*, 4> kMigrations = {
    // 1: signs and their append-only revisions.
    R"sql(
CREATE TABLE signs (
  id         INTEGER PRIMARY KEY,
  created_at TEXT NOT NULL
);
CREATE TABLE revisions (
  id           INTEGER PRIMARY KEY,
  sign_id      INTEGER NOT NULL REFERENCES signs(id),
  number       INTEGER NOT NULL CHECK (number >= 1),
  created_at   TEXT NOT NULL,
  transcriber  TEXT NOT NULL DEFAULT '',
  gloss        TEXT NOT NULL,
  notes        TEXT NOT NULL DEFAULT '',
  deleted      INTEGER NOT NULL DEFAULT 0 CHECK (deleted IN (0, 1)),
  dominant     TEXT NOT NULL,
  non_dominant TEXT,
  end_shape    TEXT,
  UNIQUE (sign_id, number)
);
CREATE TRIGGER revisions_append_only_update BEFORE UPDATE ON revisions
BEGIN SELECT RAISE(ABORT, 'revisions are append-only'); END;
CREATE TRIGGER revisions_append_only_delete BEFORE DELETE ON revisions
BEGIN SELECT RAISE(ABORT, 'revisions are append-only'); END;
CREATE TRIGGER signs_no_delete BEFORE DELETE ON signs
BEGIN SELECT RAISE(ABORT, 'signs are never deleted; append a deleted revision'); END;
)sql",
    // 2: restore links, a folded gloss for case-insensitive search (SQLite's
    // own lower() folds ASCII only), and a view of the current revisions.
    R"sql(
ALTER TABLE revisions ADD COLUMN restored_from INTEGER;
ALTER TABLE revisions ADD COLUMN gloss_key TEXT;
DROP TRIGGER revisions_append_only_update;
UPDATE revisions SET gloss_key = handshape_fold(gloss);
CREATE TRIGGER revisions_append_only_update BEFORE UPDATE ON revisions
BEGIN SELECT RAISE(ABORT, 'revisions are append-only'); END;
CREATE INDEX revisions_gloss_key ON revisions (gloss_key);
CREATE VIEW current_revisions AS
  SELECT r.* FROM revisions r
  WHERE r.number = (SELECT MAX(number) FROM revisions WHERE sign_id = r.sign_id);
)sql",
    // 3: accounts (docs/studio.md, "Accounts"): users, their sessions (a
    // hash of the token, never the token) and reviewers' verdicts, which are
    // append-only like revisions. Revisions are untouched.
    R"sql(
CREATE TABLE users (
  id            INTEGER PRIMARY KEY,
  name          TEXT NOT NULL UNIQUE,
  password_hash TEXT NOT NULL,
  role          TEXT NOT NULL CHECK (role IN ('transcriber', 'reviewer', 'admin')),
  created_at    TEXT NOT NULL,
  disabled      INTEGER NOT NULL DEFAULT 0 CHECK (disabled IN (0, 1))
);
CREATE TABLE sessions (
  token_hash TEXT PRIMARY KEY,
  user_id    INTEGER NOT NULL REFERENCES users(id),
  created_at TEXT NOT NULL,
  expires_at TEXT NOT NULL
);
CREATE INDEX sessions_user ON sessions (user_id);
CREATE TABLE reviews (
  id          INTEGER PRIMARY KEY,
  sign_id     INTEGER NOT NULL,
  revision    INTEGER NOT NULL,
  reviewer_id INTEGER NOT NULL REFERENCES users(id),
  verdict     TEXT NOT NULL CHECK (verdict IN ('approved', 'changes_requested')),
  comment     TEXT NOT NULL DEFAULT '',
  created_at  TEXT NOT NULL,
  FOREIGN KEY (sign_id, revision) REFERENCES revisions(sign_id, number)
);
CREATE INDEX reviews_revision ON reviews (sign_id, revision);
CREATE TRIGGER reviews_append_only_update BEFORE UPDATE ON reviews
BEGIN SELECT RAISE(ABORT, 'reviews are append-only'); END;
CREATE TRIGGER reviews_append_only_delete BEFORE DELETE ON reviews
BEGIN SELECT RAISE(ABORT, 'reviews are append-only'); END;
CREATE TRIGGER users_no_delete BEFORE DELETE ON users
BEGIN SELECT RAISE(ABORT, 'users are never deleted; disable them'); END;
)sql",
    // 4: every revision's notation (docs/notation.md, "In the lexicon"): one
    // column per feature, so a search by feature is an indexed equality.
    // Existing revisions get theirs from handshape_notation, the same C++ as
    // every new write (revisionNotation); the append-only trigger is lifted
    // for this one backfill, as migration 2 did.
    R"sql(
ALTER TABLE revisions ADD COLUMN notation_hamnosys TEXT;
ALTER TABLE revisions ADD COLUMN notation_sigml TEXT;
ALTER TABLE revisions ADD COLUMN notation_base TEXT;
ALTER TABLE revisions ADD COLUMN notation_thumb TEXT;
ALTER TABLE revisions ADD COLUMN notation_finger_shape TEXT;
ALTER TABLE revisions ADD COLUMN notation_selected TEXT;
ALTER TABLE revisions ADD COLUMN notation_flexion TEXT;
ALTER TABLE revisions ADD COLUMN notation_spread INTEGER CHECK (notation_spread IN (0, 1));
ALTER TABLE revisions ADD COLUMN notation_thumb_position TEXT;
ALTER TABLE revisions ADD COLUMN notation_thumb_contact INTEGER CHECK (notation_thumb_contact IN (0, 1));
ALTER TABLE revisions ADD COLUMN notation_handconfig TEXT;
ALTER TABLE revisions ADD COLUMN notation_non_dominant_hamnosys TEXT;
ALTER TABLE revisions ADD COLUMN notation_non_dominant_sigml TEXT;
DROP TRIGGER revisions_append_only_update;
UPDATE revisions SET
  notation_hamnosys = handshape_notation(dominant, 0),
  notation_sigml = handshape_notation(dominant, 1),
  notation_base = handshape_notation(dominant, 2),
  notation_thumb = handshape_notation(dominant, 3),
  notation_finger_shape = handshape_notation(dominant, 4),
  notation_selected = handshape_notation(dominant, 5),
  notation_flexion = handshape_notation(dominant, 6),
  notation_spread = CAST(handshape_notation(dominant, 7) AS INTEGER),
  notation_thumb_position = handshape_notation(dominant, 8),
  notation_thumb_contact = CAST(handshape_notation(dominant, 9) AS INTEGER),
  notation_handconfig = handshape_notation(dominant, 10),
  notation_non_dominant_hamnosys = handshape_notation(non_dominant, 0),
  notation_non_dominant_sigml = handshape_notation(non_dominant, 1);
CREATE TRIGGER revisions_append_only_update BEFORE UPDATE ON revisions
BEGIN SELECT RAISE(ABORT, 'revisions are append-only'); END;
CREATE INDEX revisions_notation_base ON revisions (notation_base);
CREATE INDEX revisions_notation_selected ON revisions (notation_selected, notation_spread);
)sql",
};

void foldFunction(sqlite3_context* context, int argc, sqlite3_value** argv) {
  if (argc != 1 || sqlite3_value_type(argv[0]) == SQLITE_NULL) {
    sqlite3_result_null(context);
    return;
  }
  const unsigned char* p = sqlite3_value_text(argv[0]);
  const int n = sqlite3_value_bytes(argv[0]);
  const std::string folded =
      foldGloss(std::string_view(reinterpret_cast<const char*>(p), static_cast<std::size_t>(n)));
  sqlite3_result_text64(context, folded.data(), folded.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
}

// handshape_notation(hand, k): column k of kNotationColumns for a
// handshape/1 JSON text; NULL for NULL (a one-handed sign's non_dominant) and
// when it does not parse (the row then reads as corrupt, as it already did). The UPDATE asks for
// eleven columns of each row in turn, so the last notation is kept and computed once per row.
void notationFunction(sqlite3_context* context, int argc, sqlite3_value** argv) {
  if (argc != 2 || sqlite3_value_type(argv[0]) != SQLITE_TEXT) {
    sqlite3_result_null(context);
    return;
  }
  const std::int64_t k = sqlite3_value_int64(argv[1]);
  if (k < 0 || k >= static_cast<std::int64_t>(kNotationColumns.size())) {
    sqlite3_result_error(context, "handshape_notation: no such notation column", -1);
    return;
  }
  const std::string json(reinterpret_cast<const char*>(sqlite3_value_text(argv[0])),
                         static_cast<std::size_t>(sqlite3_value_bytes(argv[0])));
  thread_local std::string last_json;
  thread_local std::optional<std::array<std::string, 11>> last;
  if (!last || json != last_json) {
    Result<Handshape> h = parseHandshape(json);
    last_json = json;
    if (h)
      last = notationValues(revisionNotation(h.value()));
    else
      last.reset();
  }
  if (!last) {
    sqlite3_result_null(context);
    return;
  }
  const std::string& v = (*last)[static_cast<std::size_t>(k)];
  sqlite3_result_text64(context, v.data(), v.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
}

}  // namespace

int latestSchemaVersion() { return static_cast<int>(kMigrations.size()); }

void registerFunctions(sqlite3* db) {
  sqlite3_create_function(db, "handshape_fold", 1, SQLITE_UTF8 | SQLITE_DETERMINISTIC, nullptr,
                          foldFunction, nullptr, nullptr);
  sqlite3_create_function(db, "handshape_notation", 2, SQLITE_UTF8 | SQLITE_DETERMINISTIC, nullptr,
                          notationFunction, nullptr, nullptr);
}

int userVersion(sqlite3* db) {
  Statement s(db, "PRAGMA user_version");
  if (!s.prepared() || s.step() != SQLITE_ROW) return -1;
  return static_cast<int>(s.integer(0));
}

Status migrate(sqlite3* db, int target) {
  HANDSHAPE_ASSERT(target >= 0 && target <= latestSchemaVersion(), "unknown schema version");
  const int from = userVersion(db);
  if (from < 0) return Error{std::string("cannot read the schema version: ") + sqlite3_errmsg(db)};
  for (int version = from + 1; version <= target; ++version) {
    std::string error;
    if (exec(db, "BEGIN IMMEDIATE", &error) != SQLITE_OK)
      return Error{"migration " + std::to_string(version) + ": " + error};
    const std::string bump = "PRAGMA user_version = " + std::to_string(version);
    if (exec(db, kMigrations[static_cast<std::size_t>(version - 1)], &error) != SQLITE_OK ||
        exec(db, bump.c_str(), &error) != SQLITE_OK || exec(db, "COMMIT", &error) != SQLITE_OK) {
      exec(db, "ROLLBACK");
      return Error{"migration " + std::to_string(version) + ": " + error};
    }
  }
  return Ok{};
}

}  // namespace handshape::lexicon_detail
