// The SQLite backend: one file, one connection, calls serialised by a mutex,
// every write one BEGIN IMMEDIATE transaction (docs/studio.md, "The lexicon").

#include "lexicon_store.h"
#include "migrations.h"
#include "sqlite_util.h"
#include <filesystem>
#include <mutex>
#include <sqlite3.h>

namespace handshape::lexicon_detail {
namespace {

class SqliteRow final : public RowView {
 public:
  explicit SqliteRow(const Statement& s) : s_(s) {}
  bool isNull(int column) const override { return s_.isNull(column); }
  std::optional<std::int64_t> integer(int column) const override {
    if (s_.type(column) != SQLITE_INTEGER) return std::nullopt;
    return s_.integer(column);
  }
  std::optional<std::string> text(int column) const override {
    if (s_.type(column) != SQLITE_TEXT) return std::nullopt;
    return s_.text(column);
  }

 private:
  const Statement& s_;
};

// A row copied out of a statement, to be decoded after the lock is released.
class CopiedRow final : public RowView {
 public:
  explicit CopiedRow(const Statement& s, int columns) {
    cells_.reserve(static_cast<std::size_t>(columns));
    for (int c = 0; c < columns; ++c) {
      Cell cell{s.type(c), 0, {}};
      if (cell.type == SQLITE_INTEGER) cell.integer = s.integer(c);
      if (cell.type == SQLITE_TEXT) cell.text = s.text(c);
      cells_.push_back(std::move(cell));
    }
  }
  bool isNull(int column) const override { return at(column).type == SQLITE_NULL; }
  std::optional<std::int64_t> integer(int column) const override {
    if (at(column).type != SQLITE_INTEGER) return std::nullopt;
    return at(column).integer;
  }
  std::optional<std::string> text(int column) const override {
    if (at(column).type != SQLITE_TEXT) return std::nullopt;
    return at(column).text;
  }

 private:
  struct Cell {
    int type;
    std::int64_t integer;
    std::string text;
  };
  const Cell& at(int column) const { return cells_[static_cast<std::size_t>(column)]; }
  std::vector<Cell> cells_;
};

std::optional<std::string> shapeText(const std::optional<Handshape>& h) {
  if (!h) return std::nullopt;
  return toJson(*h).dump();
}

// BEGIN IMMEDIATE takes the write lock up front, so two writers never
// deadlock upgrading read locks; the destructor rolls back unless committed.
class Transaction {
 public:
  explicit Transaction(sqlite3* db) : db_(db) { code_ = exec(db_, "BEGIN IMMEDIATE"); }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction() {
    if (code_ == SQLITE_OK && !committed_) exec(db_, "ROLLBACK");
  }
  int beginCode() const { return code_; }
  int commit() {
    const int rc = exec(db_, "COMMIT");
    committed_ = rc == SQLITE_OK;
    return rc;
  }

 private:
  sqlite3* db_;
  int code_;
  bool committed_ = false;
};

class SqliteStore final : public LexiconStore {
 public:
  SqliteStore(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  ~SqliteStore() override { sqlite3_close_v2(db_); }

  LexiconStatus write(const WriteWork& work) override {
    std::lock_guard lock(mutex_);
    Transaction tx(db_);
    if (tx.beginCode() != SQLITE_OK) return storageError("starting a write", tx.beginCode());
    Writer writer(*this);
    if (LexiconStatus failed = work(writer)) return failed;
    if (const int rc = tx.commit(); rc != SQLITE_OK) return storageError("committing", rc);
    return std::nullopt;
  }

  LexiconResult<Revision> latest(std::int64_t sign_id) override {
    std::lock_guard lock(mutex_);
    return latestLocked(sign_id);
  }
  LexiconResult<Revision> revision(std::int64_t sign_id, int number) override {
    std::lock_guard lock(mutex_);
    return revisionLocked(sign_id, number);
  }
  LexiconResult<std::vector<Revision>> history(std::int64_t sign_id) override {
    return decodeAll([&]() -> LexiconResult<std::vector<CopiedRow>> {
      std::lock_guard lock(mutex_);
      Statement s(db_, std::string("SELECT ") + kRevisionColumns +
                           " FROM revisions WHERE sign_id = ?1 ORDER BY number");
      if (!s.prepared()) return storageError("reading history", s.prepareCode());
      s.bind(1, sign_id);
      return copyAll(s, "reading history");
    }());
  }
  LexiconResult<std::vector<Revision>> findByGlossKey(const std::string& key, bool include_deleted,
                                                      int limit, int offset) override {
    return decodeAll([&]() -> LexiconResult<std::vector<CopiedRow>> {
      std::lock_guard lock(mutex_);
      Statement s(db_, std::string("SELECT ") + kRevisionColumns +
                           " FROM current_revisions WHERE instr(gloss_key, ?1) > 0"
                           " AND (?2 OR deleted = 0)"
                           " ORDER BY instr(gloss_key, ?1) = 1 DESC, gloss_key, sign_id"
                           " LIMIT ?3 OFFSET ?4");
      if (!s.prepared()) return storageError("searching", s.prepareCode());
      s.bind(1, std::string_view(key));
      s.bind(2, include_deleted ? 1 : 0);
      s.bind(3, limit);
      s.bind(4, offset);
      return copyAll(s, "searching");
    }());
  }
  LexiconResult<std::vector<Revision>> findByNotation(const std::vector<NotationFilter>& filters,
                                                      bool include_deleted, int limit,
                                                      int offset) override {
    std::string sql = std::string("SELECT ") + kRevisionColumns + " FROM current_revisions WHERE ";
    int n = 0;
    for (const NotationFilter& f : filters)
      sql += f.column + " = ?" + std::to_string(++n) + " AND ";
    sql += "(?" + std::to_string(n + 1) + " OR deleted = 0) ORDER BY sign_id LIMIT ?" +
           std::to_string(n + 2) + " OFFSET ?" + std::to_string(n + 3);
    return decodeAll([&]() -> LexiconResult<std::vector<CopiedRow>> {
      std::lock_guard lock(mutex_);
      Statement s(db_, sql);
      if (!s.prepared()) return storageError("searching by notation", s.prepareCode());
      for (std::size_t k = 0; k < filters.size(); ++k)
        s.bind(static_cast<int>(k + 1), std::string_view(filters[k].value));
      s.bind(n + 1, include_deleted ? 1 : 0);
      s.bind(n + 2, limit);
      s.bind(n + 3, offset);
      return copyAll(s, "searching by notation");
    }());
  }
  LexiconResult<std::vector<Revision>> currentSigns() override {
    return decodeAll([&]() -> LexiconResult<std::vector<CopiedRow>> {
      std::lock_guard lock(mutex_);
      Statement s(db_, std::string("SELECT ") + kRevisionColumns +
                           " FROM current_revisions WHERE deleted = 0 ORDER BY sign_id");
      if (!s.prepared()) return storageError("searching", s.prepareCode());
      return copyAll(s, "searching");
    }());
  }
  LexiconResult<std::int64_t> signCount() override {
    std::lock_guard lock(mutex_);
    Statement s(db_, "SELECT COUNT(*) FROM signs");
    if (!s.prepared()) return storageError("counting", s.prepareCode());
    if (const int rc = s.step(); rc != SQLITE_ROW) return storageError("counting", rc);
    return s.integer(0);
  }
  LexiconResult<std::vector<Revision>> allRevisions() override {
    return decodeAll([&]() -> LexiconResult<std::vector<CopiedRow>> {
      std::lock_guard lock(mutex_);
      Statement s(db_, std::string("SELECT ") + kRevisionColumns +
                           " FROM revisions ORDER BY sign_id, number");
      if (!s.prepared()) return storageError("exporting", s.prepareCode());
      return copyAll(s, "exporting");
    }());
  }
  LexiconResult<std::vector<SqlRow>> query(const std::string& sql,
                                           const std::vector<SqlParam>& params,
                                           const std::string& what) override {
    std::lock_guard lock(mutex_);
    Statement s(db_, sql);
    if (!s.prepared()) return storageError(what, s.prepareCode());
    for (std::size_t i = 0; i < params.size(); ++i) s.bind(static_cast<int>(i + 1), params[i]);
    std::vector<SqlRow> rows;
    const int columns = s.columnCount();
    for (;;) {
      const int rc = s.step();
      if (rc == SQLITE_DONE) return rows;
      if (rc == SQLITE_CONSTRAINT_UNIQUE || rc == SQLITE_CONSTRAINT_PRIMARYKEY)
        return LexiconError{LexiconErrorKind::Conflict, what + ": already exists"};
      if (rc != SQLITE_ROW) return storageError(what, rc);
      SqlRow row;
      for (int c = 0; c < columns; ++c)
        row.push_back(s.isNull(c) ? std::nullopt : std::optional<std::string>(s.text(c)));
      rows.push_back(std::move(row));
    }
  }

 private:
  // Called inside write(), which holds the mutex and the file's write lock,
  // so "latest" cannot change before the commit.
  class Writer final : public StoreWriter {
   public:
    explicit Writer(SqliteStore& store) : store_(store) {}
    LexiconResult<Revision> latestForUpdate(std::int64_t sign_id) override {
      return store_.latestLocked(sign_id);
    }
    LexiconResult<Revision> revision(std::int64_t sign_id, int number) override {
      return store_.revisionLocked(sign_id, number);
    }
    LexiconResult<std::int64_t> insertSign(const std::string& created_at,
                                           std::optional<std::int64_t> id) override {
      return store_.insertSign(created_at, id);
    }
    LexiconStatus insertRevision(const Revision& r) override { return store_.insertRevision(r); }

   private:
    SqliteStore& store_;
  };

  LexiconResult<std::int64_t> insertSign(const std::string& created_at,
                                         std::optional<std::int64_t> id) {
    Statement s(db_, "INSERT INTO signs (id, created_at) VALUES (?1, ?2)");
    if (!s.prepared()) return storageError("creating sign", s.prepareCode());
    if (id)
      s.bind(1, *id);
    else
      s.bindNull(1);  // an INTEGER PRIMARY KEY given NULL takes the next id
    s.bind(2, std::string_view(created_at));
    if (const int rc = s.step(); rc != SQLITE_DONE) return storageError("creating sign", rc);
    return static_cast<std::int64_t>(sqlite3_last_insert_rowid(db_));
  }
  LexiconStatus insertRevision(const Revision& r) {
    Statement s(db_,
                "INSERT INTO revisions (sign_id, number, created_at, transcriber, gloss, "
                "gloss_key, notes, deleted, dominant, non_dominant, end_shape, restored_from, "
                "notation_hamnosys, notation_sigml, notation_base, notation_thumb, "
                "notation_finger_shape, notation_selected, notation_flexion, notation_spread, "
                "notation_thumb_position, notation_thumb_contact, notation_handconfig, "
                "notation_non_dominant_hamnosys, notation_non_dominant_sigml) "
                "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, "
                "?17, ?18, ?19, ?20, ?21, ?22, ?23, ?24, ?25)");
    if (!s.prepared()) return storageError("writing revision", s.prepareCode());
    s.bind(1, r.sign_id);
    s.bind(2, r.number);
    s.bind(3, std::string_view(r.created_at));
    s.bind(4, std::string_view(r.content.transcriber));
    s.bind(5, std::string_view(r.content.gloss));
    s.bind(6, std::string_view(foldGloss(r.content.gloss)));
    s.bind(7, std::string_view(r.content.notes));
    s.bind(8, r.deleted ? 1 : 0);
    s.bind(9, std::string_view(toJson(r.content.dominant).dump()));
    s.bind(10, shapeText(r.content.non_dominant));
    s.bind(11, shapeText(r.content.end));
    if (r.restored_from)
      s.bind(12, *r.restored_from);
    else
      s.bindNull(12);
    const std::array<std::string, 11> notation = notationValues(r.notation);
    for (std::size_t k = 0; k < notation.size(); ++k)
      s.bind(13 + static_cast<int>(k), std::string_view(notation[k]));
    s.bind(24, r.non_dominant_hamnosys);
    s.bind(25, r.non_dominant_sigml);
    if (const int rc = s.step(); rc != SQLITE_DONE) return storageError("writing revision", rc);
    return std::nullopt;
  }

  LexiconError storageError(const std::string& what, int code) const {
    const bool busy = code == SQLITE_BUSY || code == SQLITE_LOCKED ||
                      (code & 0xFF) == SQLITE_BUSY || (code & 0xFF) == SQLITE_LOCKED;
    return {busy ? LexiconErrorKind::Busy : LexiconErrorKind::Storage,
            "lexicon " + path_ + ": " + what + ": " + sqlite3_errmsg(db_)};
  }

  // Steps a statement (under the lock) and copies its rows; decodeAll then
  // validates and parses them (the JSON handshapes are most of a read's
  // time) after the lock is released, so a big read such as a handshape
  // search's scan of every sign holds the one connection only while SQLite
  // itself works.
  LexiconResult<std::vector<CopiedRow>> copyAll(Statement& s, const char* what) const {
    std::vector<CopiedRow> out;
    for (;;) {
      const int rc = s.step();
      if (rc == SQLITE_DONE) return out;
      if (rc != SQLITE_ROW) return storageError(what, rc);
      out.emplace_back(s, kRevisionColumnCount);
    }
  }
  LexiconResult<std::vector<Revision>> decodeAll(LexiconResult<std::vector<CopiedRow>> rows) const {
    if (!rows) return rows.failure();
    std::vector<Revision> out;
    out.reserve(rows.value().size());
    for (const CopiedRow& row : rows.value()) {
      LexiconResult<Revision> r = decodeRevision(row, path_);
      if (!r) return r.failure();
      out.push_back(std::move(r).value());
    }
    return out;
  }

  LexiconResult<std::vector<Revision>> readAll(Statement& s, const char* what) const {
    std::vector<Revision> out;
    for (;;) {
      const int rc = s.step();
      if (rc == SQLITE_DONE) return out;
      if (rc != SQLITE_ROW) return storageError(what, rc);
      LexiconResult<Revision> r = decodeRevision(SqliteRow(s), path_);
      if (!r) return r.failure();
      out.push_back(std::move(r).value());
    }
  }

  LexiconResult<Revision> revisionLocked(std::int64_t sign_id, int number) const {
    Statement s(db_, std::string("SELECT ") + kRevisionColumns +
                         " FROM revisions WHERE sign_id = ?1 AND number = ?2");
    if (!s.prepared()) return storageError("reading revision", s.prepareCode());
    s.bind(1, sign_id);
    s.bind(2, number);
    LexiconResult<std::vector<Revision>> rows = readAll(s, "reading revision");
    if (!rows) return rows.failure();
    if (rows.value().empty())
      return LexiconError{
          LexiconErrorKind::NotFound,
          "sign " + std::to_string(sign_id) + " has no revision " + std::to_string(number)};
    return rows.value().front();
  }

  LexiconResult<Revision> latestLocked(std::int64_t sign_id) const {
    Statement s(db_, std::string("SELECT ") + kRevisionColumns +
                         " FROM revisions WHERE sign_id = ?1 ORDER BY number DESC LIMIT 1");
    if (!s.prepared()) return storageError("reading sign", s.prepareCode());
    s.bind(1, sign_id);
    LexiconResult<std::vector<Revision>> rows = readAll(s, "reading sign");
    if (!rows) return rows.failure();
    if (rows.value().empty())
      return LexiconError{LexiconErrorKind::NotFound, "no sign " + std::to_string(sign_id)};
    return rows.value().front();
  }

  sqlite3* db_;
  std::string path_;
  std::mutex mutex_;  // one connection; calls are serialised
};

}  // namespace

LexiconResult<std::unique_ptr<LexiconStore>> openSqliteStore(const std::string& path,
                                                             const StoreOptions& options) {
  auto fail = [&](const std::string& what) {
    return LexiconError{LexiconErrorKind::Storage, "lexicon " + path + ": " + what};
  };
  if (path.empty()) return fail("no file name given");
  std::error_code ec;
  if (!options.create && !std::filesystem::exists(path, ec)) return fail("no such file");
  sqlite3* db = nullptr;
  const int rc =
      sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  // The store owns the handle from here, so every early return closes it.
  auto store = std::make_unique<SqliteStore>(db, path);
  if (rc != SQLITE_OK)
    return fail(std::string("cannot open: ") + (db ? sqlite3_errmsg(db) : sqlite3_errstr(rc)));
  sqlite3_extended_result_codes(db, 1);
  sqlite3_busy_timeout(db, options.busy_timeout_ms);
  registerFunctions(db);
  const int version = userVersion(db);
  if (version < 0) return fail(std::string("not a lexicon: ") + sqlite3_errmsg(db));
  if (version > latestSchemaVersion())
    return fail("written by a newer handshape (schema version " + std::to_string(version) +
                "; this build reads up to " + std::to_string(latestSchemaVersion()) + ")");
  if (version == 0 && !options.create) return fail("not a lexicon (an empty database)");
  {
    Statement wal(db, "PRAGMA journal_mode = WAL");
    if (!wal.prepared() || wal.step() != SQLITE_ROW || wal.text(0) != "wal")
      return fail(std::string("cannot switch to WAL mode: ") + sqlite3_errmsg(db));
  }
  std::string error;
  if (exec(db, "PRAGMA foreign_keys = ON", &error) != SQLITE_OK) return fail(error);
  // NORMAL is durable in WAL mode except for the last commits on power loss,
  // and never corrupts (sqlite.org/pragma.html#pragma_synchronous).
  if (exec(db, "PRAGMA synchronous = NORMAL", &error) != SQLITE_OK) return fail(error);
  if (Status s = migrate(db, latestSchemaVersion()); !s) return fail(s.error());
  return std::unique_ptr<LexiconStore>(std::move(store));
}

}  // namespace handshape::lexicon_detail
