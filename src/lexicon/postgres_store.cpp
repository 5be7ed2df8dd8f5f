// The PostgreSQL backend (docs/studio.md, "A team lexicon"): a bounded pool
// of connections, calls running side by side, every write one transaction.
//
// "Save on top of revision N" locks the sign's row (SELECT ... FOR UPDATE)
// before reading its latest revision, so two writers of one sign queue on the
// lock and the second reads what the first committed (READ COMMITTED takes a
// new snapshot per statement): it appends N+2 or gets its 409, never a lost
// update. Writers of different signs do not wait for each other. A writer
// that waits longer than lock_timeout gets Busy, as with SQLite's busy
// timeout. The unique (sign_id, number) key is the backstop for any client
// that writes without taking the lock.

#include "lexicon_store.h"
#include "migrations.h"
#include "pg_migrations.h"
#include "pg_util.h"
#include <algorithm>
#include <charconv>

namespace handshape::lexicon_detail {
namespace {

constexpr Oid kBoolOid = 16;  // pg_type.oid of boolean (catalog/pg_type.h is a server header)

class PgRow final : public RowView {
 public:
  PgRow(const PGresult* r, int row) : r_(r), row_(row) {}
  bool isNull(int column) const override { return PQgetisnull(r_, row_, column) != 0; }
  std::optional<std::int64_t> integer(int column) const override {
    if (isNull(column)) return std::nullopt;
    const char* v = PQgetvalue(r_, row_, column);
    const int n = PQgetlength(r_, row_, column);
    if (PQftype(r_, column) == kBoolOid) {
      if (n == 1 && (v[0] == 't' || v[0] == 'f')) return v[0] == 't' ? 1 : 0;
      return std::nullopt;
    }
    std::int64_t out = 0;
    const auto [end, ec] = std::from_chars(v, v + n, out);
    if (ec != std::errc{} || end != v + n) return std::nullopt;
    return out;
  }
  std::optional<std::string> text(int column) const override {
    if (isNull(column)) return std::nullopt;
    return std::string(PQgetvalue(r_, row_, column),
                       static_cast<std::size_t>(PQgetlength(r_, row_, column)));
  }

 private:
  const PGresult* r_;
  int row_;
};

PgParam shapeText(const std::optional<Handshape>& h) {
  if (!h) return std::nullopt;
  return toJson(*h).dump();
}

// SQLSTATEs: the transaction can simply be run again.
bool retryable(const std::string& state) {
  return state == "40001" || state == "40P01";  // serialization failure, deadlock
}

const std::string kSelect = std::string("SELECT ") + kRevisionColumns;

std::vector<PgParam> insertParams(const Revision& r) {
  std::vector<PgParam> params = {
      std::to_string(r.sign_id),
      std::to_string(r.number),
      r.created_at,
      r.content.transcriber,
      r.content.gloss,
      foldGloss(r.content.gloss),
      r.content.notes,
      r.deleted ? "true" : "false",
      toJson(r.content.dominant).dump(),
      shapeText(r.content.non_dominant),
      shapeText(r.content.end),
      r.restored_from ? PgParam(std::to_string(*r.restored_from)) : std::nullopt};
  for (std::string& v : notationValues(r.notation)) params.emplace_back(std::move(v));
  params.push_back(r.non_dominant_hamnosys);
  params.push_back(r.non_dominant_sigml);
  return params;
}

class PostgresStore final : public LexiconStore {
 public:
  PostgresStore(std::string conninfo, std::string name, const StoreOptions& options)
      : name_(name),
        pool_(std::move(conninfo), std::move(name), options.pool_size, options.busy_timeout_ms,
              {.lock_timeout_ms = options.busy_timeout_ms,
               .statement_timeout_ms = options.statement_timeout_ms}) {}

  PgPool& pool() { return pool_; }

  LexiconStatus write(const WriteWork& work) override {
    // A few attempts: a serialization failure or deadlock is retried, and so
    // is a pooled connection found dead at BEGIN (nothing was sent, so
    // nothing can have been written twice). A failure after BEGIN on a broken
    // connection is reported, never retried: the COMMIT may have landed.
    constexpr int kAttempts = 4;
    for (int attempt = 1;; ++attempt) {
      LexiconResult<PgPool::Lease> lease = pool_.acquire();
      if (!lease) return lease.failure();
      PGconn* conn = lease.value().get();
      // READ COMMITTED whatever the server's default: each statement sees what
      // committed before it, so the read after the row lock sees the last
      // writer's revision (at REPEATABLE READ it would not, and the insert
      // would then fail on the unique key instead).
      PgResult begin = pgExec(conn, "BEGIN ISOLATION LEVEL READ COMMITTED");
      if (!pgOk(begin)) {
        if (lease.value().reused() && lease.value().broken() && attempt < kAttempts) continue;
        return error(conn, begin, "starting a write");
      }
      Writer writer(*this, conn);
      LexiconStatus failed = work(writer);
      if (!failed) {
        PgResult commit = pgExec(conn, "COMMIT");
        if (pgOk(commit)) return std::nullopt;
        if (retryable(pgState(commit)) && attempt < kAttempts) continue;
        return error(conn, commit, "committing");
      }
      pgExec(conn, "ROLLBACK");
      if (writer.retry && attempt < kAttempts) continue;
      return failed;
    }
  }

  LexiconResult<Revision> latest(std::int64_t sign_id) override {
    return readOne(kSelect + " FROM revisions WHERE sign_id = $1 ORDER BY number DESC LIMIT 1",
                   {std::to_string(sign_id)}, "reading sign", "no sign " + std::to_string(sign_id));
  }
  LexiconResult<Revision> revision(std::int64_t sign_id, int number) override {
    return readOne(
        kSelect + " FROM revisions WHERE sign_id = $1 AND number = $2",
        {std::to_string(sign_id), std::to_string(number)}, "reading revision",
        "sign " + std::to_string(sign_id) + " has no revision " + std::to_string(number));
  }
  LexiconResult<std::vector<Revision>> history(std::int64_t sign_id) override {
    return read(kSelect + " FROM revisions WHERE sign_id = $1 ORDER BY number",
                {std::to_string(sign_id)}, "reading history");
  }
  LexiconResult<std::vector<Revision>> findByGlossKey(const std::string& key, bool include_deleted,
                                                      int limit, int offset) override {
    // COLLATE "C": byte order, as SQLite's, whatever the database's locale.
    return read(
        kSelect +
            " FROM current_revisions WHERE strpos(gloss_key, $1) > 0"
            " AND ($2::boolean OR NOT deleted)"
            " ORDER BY strpos(gloss_key, $1) = 1 DESC, gloss_key COLLATE \"C\", sign_id"
            " LIMIT $3 OFFSET $4",
        {key, include_deleted ? "true" : "false", std::to_string(limit), std::to_string(offset)},
        "searching");
  }
  LexiconResult<std::vector<Revision>> findByNotation(const std::vector<NotationFilter>& filters,
                                                      bool include_deleted, int limit,
                                                      int offset) override {
    std::string sql = kSelect + " FROM current_revisions WHERE ";
    std::vector<PgParam> params;
    for (const NotationFilter& f : filters) {
      params.emplace_back(f.value);
      // The 0/1 columns are integers; every value is bound as text.
      const bool flag = f.column == "notation_spread" || f.column == "notation_thumb_contact";
      sql +=
          f.column + " = $" + std::to_string(params.size()) + (flag ? "::integer" : "") + " AND ";
    }
    params.emplace_back(include_deleted ? "true" : "false");
    sql += "($" + std::to_string(params.size()) + "::boolean OR NOT deleted) ORDER BY sign_id";
    params.emplace_back(std::to_string(limit));
    sql += " LIMIT $" + std::to_string(params.size());
    params.emplace_back(std::to_string(offset));
    sql += " OFFSET $" + std::to_string(params.size());
    return read(sql, params, "searching by notation");
  }
  LexiconResult<std::vector<Revision>> currentSigns() override {
    return read(kSelect + " FROM current_revisions WHERE NOT deleted ORDER BY sign_id", {},
                "searching");
  }
  LexiconResult<std::int64_t> signCount() override {
    std::int64_t count = 0;
    LexiconStatus status = withConnection([&](PGconn* conn) -> LexiconStatus {
      PgResult r = pgExec(conn, "SELECT count(*) FROM signs");
      if (!pgOk(r)) return error(conn, r, "counting");
      count = std::stoll(PQgetvalue(r.get(), 0, 0));
      return std::nullopt;
    });
    if (status) return *status;
    return count;
  }
  LexiconResult<std::vector<Revision>> allRevisions() override {
    // One statement, so one snapshot: an export never sees half a write.
    return read(kSelect + " FROM revisions ORDER BY sign_id, number", {}, "exporting");
  }
  LexiconResult<std::vector<SqlRow>> query(const std::string& sql,
                                           const std::vector<SqlParam>& params,
                                           const std::string& what) override {
    // The statements are written with SQLite's ?N; libpq numbers them $N.
    std::string pg_sql = sql;
    std::replace(pg_sql.begin(), pg_sql.end(), '?', '$');
    std::vector<SqlRow> rows;
    auto run = [&](PGconn* conn) -> LexiconStatus {
      PgResult r = pgExec(conn, pg_sql, params);
      if (!pgOk(r)) {
        if (pgState(r) == "23505")
          return LexiconError{LexiconErrorKind::Conflict, what + ": already exists"};
        return error(conn, r, what);
      }
      rows.clear();
      for (int i = 0; i < PQntuples(r.get()); ++i) {
        SqlRow row;
        for (int c = 0; c < PQnfields(r.get()); ++c)
          row.push_back(PQgetisnull(r.get(), i, c) != 0
                            ? std::nullopt
                            : std::optional<std::string>(PQgetvalue(r.get(), i, c)));
        rows.push_back(std::move(row));
      }
      return std::nullopt;
    };
    if (pg_sql.starts_with("SELECT")) {
      if (LexiconStatus status = withConnection(run)) return *status;
      return rows;
    }
    // A write, as write() runs one: a pooled connection found dead at BEGIN
    // is replaced (nothing was sent); a failure after BEGIN is reported,
    // never repeated, since the COMMIT may have landed.
    constexpr int kAttempts = 4;
    for (int attempt = 1;; ++attempt) {
      LexiconResult<PgPool::Lease> lease = pool_.acquire();
      if (!lease) return lease.failure();
      PGconn* conn = lease.value().get();
      PgResult begin = pgExec(conn, "BEGIN");
      if (!pgOk(begin)) {
        if (lease.value().reused() && lease.value().broken() && attempt < kAttempts) continue;
        return error(conn, begin, what);
      }
      if (LexiconStatus failed = run(conn)) {
        pgExec(conn, "ROLLBACK");
        return *failed;
      }
      PgResult commit = pgExec(conn, "COMMIT");
      if (!pgOk(commit)) return error(conn, commit, what);
      return rows;
    }
  }

 private:
  class Writer final : public StoreWriter {
   public:
    Writer(PostgresStore& store, PGconn* conn) : store_(store), conn_(conn) {}
    bool retry = false;  // the failure was a serialization failure or deadlock

    LexiconResult<Revision> latestForUpdate(std::int64_t sign_id) override {
      PgResult lock =
          pgExec(conn_, "SELECT id FROM signs WHERE id = $1 FOR UPDATE", {std::to_string(sign_id)});
      if (!pgOk(lock)) return failed(lock, "locking sign");
      if (PQntuples(lock.get()) == 0)
        return LexiconError{LexiconErrorKind::NotFound, "no sign " + std::to_string(sign_id)};
      return one(kSelect + " FROM revisions WHERE sign_id = $1 ORDER BY number DESC LIMIT 1",
                 {std::to_string(sign_id)}, "reading sign", "no sign " + std::to_string(sign_id));
    }
    LexiconResult<Revision> revision(std::int64_t sign_id, int number) override {
      return one(kSelect + " FROM revisions WHERE sign_id = $1 AND number = $2",
                 {std::to_string(sign_id), std::to_string(number)}, "reading revision",
                 "sign " + std::to_string(sign_id) + " has no revision " + std::to_string(number));
    }
    LexiconResult<std::int64_t> insertSign(const std::string& created_at,
                                           std::optional<std::int64_t> id) override {
      PgResult r =
          id ? pgExec(conn_, "INSERT INTO signs (id, created_at) VALUES ($1, $2) RETURNING id",
                      {std::to_string(*id), created_at})
             : pgExec(conn_, "INSERT INTO signs (created_at) VALUES ($1) RETURNING id",
                      {created_at});
      if (!pgOk(r)) return failed(r, "creating sign");
      if (id) {
        // An explicit id does not move the identity sequence; without this
        // the next new sign would be handed an id that is taken.
        PgResult seq = pgExec(conn_,
                              "SELECT setval(pg_get_serial_sequence('signs', 'id'), "
                              "(SELECT max(id) FROM signs))");
        if (!pgOk(seq)) return failed(seq, "creating sign");
      }
      return std::stoll(PQgetvalue(r.get(), 0, 0));
    }
    LexiconStatus insertRevision(const Revision& r) override {
      PgResult ins = pgExec(
          conn_,
          "INSERT INTO revisions (sign_id, number, created_at, transcriber, gloss, gloss_key, "
          "notes, deleted, dominant, non_dominant, end_shape, restored_from, "
          "notation_hamnosys, notation_sigml, notation_base, notation_thumb, "
          "notation_finger_shape, notation_selected, notation_flexion, notation_spread, "
          "notation_thumb_position, notation_thumb_contact, notation_handconfig, "
          "notation_non_dominant_hamnosys, notation_non_dominant_sigml) "
          "VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14, $15, $16, $17, "
          "$18, $19, $20, $21, $22, $23, $24, $25)",
          insertParams(r));
      if (!pgOk(ins)) {
        if (pgState(ins) == "23505" && r.number > 1)  // unique (sign_id, number)
          return LexiconError{LexiconErrorKind::Conflict,
                              "sign " + std::to_string(r.sign_id) + " revision " +
                                  std::to_string(r.number) + " was written by someone else"};
        return failed(ins, "writing revision");
      }
      return std::nullopt;
    }

   private:
    LexiconError failed(const PgResult& r, const std::string& what) {
      retry = retryable(pgState(r));
      return store_.error(conn_, r, what);
    }
    LexiconResult<Revision> one(const std::string& sql, const std::vector<PgParam>& params,
                                const std::string& what, const std::string& missing) {
      PgResult r = pgExec(conn_, sql, params);
      if (!pgOk(r)) return failed(r, what);
      LexiconResult<std::vector<Revision>> rows = store_.decodeAll(r);
      if (!rows) return rows.failure();
      if (rows.value().empty()) return LexiconError{LexiconErrorKind::NotFound, missing};
      return rows.value().front();
    }

    PostgresStore& store_;
    PGconn* conn_;
  };

  LexiconError error(PGconn* conn, const PgResult& r, const std::string& what) const {
    const std::string state = pgState(r);
    // lock_not_available (lock_timeout), query_canceled, too_many_connections.
    const bool busy = state == "55P03" || state == "57014" || state == "53300";
    if (PQstatus(conn) != CONNECTION_OK || state.starts_with("08"))
      return {LexiconErrorKind::Unavailable,
              "lexicon " + name_ + ": " + what + ": lost the connection: " + pgMessage(conn, r)};
    return {busy ? LexiconErrorKind::Busy : LexiconErrorKind::Storage,
            "lexicon " + name_ + ": " + what + ": " + pgMessage(conn, r)};
  }

  LexiconResult<std::vector<Revision>> decodeAll(const PgResult& r) const {
    std::vector<Revision> out;
    const int n = PQntuples(r.get());
    out.reserve(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      LexiconResult<Revision> rev = decodeRevision(PgRow(r.get(), i), name_);
      if (!rev) return rev.failure();
      out.push_back(std::move(rev).value());
    }
    return out;
  }

  // Runs a read on a pooled connection; once more on a new connection when a
  // pooled one turns out to have died while idle (a read is safe to repeat).
  LexiconStatus withConnection(const std::function<LexiconStatus(PGconn*)>& work) {
    for (int attempt = 1;; ++attempt) {
      LexiconResult<PgPool::Lease> lease = pool_.acquire();
      if (!lease) return lease.failure();
      LexiconStatus status = work(lease.value().get());
      if (status && lease.value().reused() && lease.value().broken() && attempt < 3) continue;
      return status;
    }
  }

  LexiconResult<std::vector<Revision>> read(const std::string& sql,
                                            const std::vector<PgParam>& params,
                                            const std::string& what) {
    // The rows are decoded after the connection is back in the pool.
    PgResult rows;
    LexiconStatus status = withConnection([&](PGconn* conn) -> LexiconStatus {
      PgResult r = pgExec(conn, sql, params);
      if (!pgOk(r)) return error(conn, r, what);
      rows = std::move(r);
      return std::nullopt;
    });
    if (status) return *status;
    return decodeAll(rows);
  }

  LexiconResult<Revision> readOne(const std::string& sql, const std::vector<PgParam>& params,
                                  const std::string& what, const std::string& missing) {
    LexiconResult<std::vector<Revision>> rows = read(sql, params, what);
    if (!rows) return rows.failure();
    if (rows.value().empty()) return LexiconError{LexiconErrorKind::NotFound, missing};
    return rows.value().front();
  }

  std::string name_;
  PgPool pool_;
};

}  // namespace

LexiconResult<std::unique_ptr<LexiconStore>> openPostgresStore(const std::string& conninfo,
                                                               const StoreOptions& options) {
  char* parse_error = nullptr;
  PQconninfoOption* parsed = PQconninfoParse(conninfo.c_str(), &parse_error);
  if (!parsed) {
    std::string message = parse_error ? parse_error : "out of memory";
    PQfreemem(parse_error);
    while (!message.empty() && message.back() == '\n') message.pop_back();
    return LexiconError{LexiconErrorKind::BadInput,
                        "lexicon: bad PostgreSQL connection string: " + message};
  }
  PQconninfoFree(parsed);
  const std::string name = pgDescribe(conninfo);
  auto store = std::make_unique<PostgresStore>(conninfo, name, options);
  // The first connection checks the server and migrates; it stays pooled.
  LexiconResult<PgPool::Lease> lease = store->pool().acquire();
  if (!lease) return lease.failure();
  PGconn* conn = lease.value().get();
  auto fail = [&](const std::string& what) {
    return LexiconError{LexiconErrorKind::Storage, "lexicon " + name + ": " + what};
  };
  PgResult encoding = pgExec(conn, "SHOW server_encoding");
  if (!pgOk(encoding)) return fail(pgMessage(conn, encoding));
  if (std::string(PQgetvalue(encoding.get(), 0, 0)) != "UTF8")
    return fail(std::string("the database's encoding is ") + PQgetvalue(encoding.get(), 0, 0) +
                "; the lexicon needs UTF8 (CREATE DATABASE ... ENCODING 'UTF8')");
  if (Status s = pgMigrate(conn, latestSchemaVersion(), options.create); !s) return fail(s.error());
  return std::unique_ptr<LexiconStore>(std::move(store));
}

}  // namespace handshape::lexicon_detail
