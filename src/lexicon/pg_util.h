#pragma once
// Small RAII helpers over libpq, private to the lexicon's PostgreSQL backend.

#include "handshape/lexicon/lexicon.h"

#include <condition_variable>
#include <libpq-fe.h>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace handshape::lexicon_detail {

struct PgResultDeleter {
  void operator()(PGresult* r) const { PQclear(r); }
};
using PgResult = std::unique_ptr<PGresult, PgResultDeleter>;

/// A statement parameter in text form; nullopt is SQL NULL.
using PgParam = std::optional<std::string>;

/// Runs one statement with text parameters ($1, $2, ...); without
/// parameters, any number of statements.
PgResult pgExec(PGconn* conn, const std::string& sql, const std::vector<PgParam>& params = {});
/// The statement succeeded (with or without rows).
bool pgOk(const PgResult& r);
/// The five-character SQLSTATE of a failed statement ("" if none).
std::string pgState(const PgResult& r);
/// The server's or libpq's message for a failed statement, on one line.
std::string pgMessage(PGconn* conn, const PgResult& r);

/// The connection string with any password removed, for messages:
/// "postgresql host=db.lab port=5432 dbname=signs user=ana". Empty if it does
/// not parse.
std::string pgDescribe(const std::string& conninfo);

/// What every connection of the lexicon sets for its session.
struct PgSessionSettings {
  /// lock_timeout: a writer waiting on a sign another holds gives up (Busy),
  /// like SQLite's busy timeout (ms).
  int lock_timeout_ms = 5000;
  /// statement_timeout: a statement running longer is cancelled (Busy); 0:
  /// no limit (ms).
  int statement_timeout_ms = 30000;
};

/// Opens one connection for the lexicon: UTF-8, a connect timeout unless the
/// string sets one, and the session settings. A server that cannot be
/// reached is Unavailable.
LexiconResult<PGconn*> pgConnect(const std::string& conninfo, const std::string& name,
                                 const PgSessionSettings& session);

/// A bounded pool of connections. acquire() hands out an idle connection,
/// opens a new one while fewer than `size` are open, or waits up to
/// `wait_ms` for one to come back (then Busy). A connection that broke, or
/// comes back inside a transaction, is closed instead of reused.
class PgPool {
 public:
  PgPool(std::string conninfo, std::string name, int size, int wait_ms, PgSessionSettings session);
  PgPool(const PgPool&) = delete;
  PgPool& operator=(const PgPool&) = delete;
  ~PgPool();

  class Lease {
   public:
    Lease(PgPool* pool, PGconn* conn, bool reused) : pool_(pool), conn_(conn), reused_(reused) {}
    Lease(Lease&& other) noexcept
        : pool_(other.pool_), conn_(std::exchange(other.conn_, nullptr)), reused_(other.reused_) {}
    Lease& operator=(Lease&&) = delete;
    Lease(const Lease&) = delete;
    ~Lease();
    PGconn* get() const { return conn_; }
    /// Came from the idle list (it may have died while idle: the server
    /// restarted, an administrator ended it), rather than just opened.
    bool reused() const { return reused_; }
    bool broken() const { return conn_ == nullptr || PQstatus(conn_) != CONNECTION_OK; }

   private:
    PgPool* pool_;
    PGconn* conn_;
    bool reused_;
  };

  LexiconResult<Lease> acquire();
  const std::string& name() const { return name_; }

 private:
  void giveBack(PGconn* conn);

  std::string conninfo_;
  std::string name_;
  int size_;
  int wait_ms_;
  PgSessionSettings session_;
  std::mutex mutex_;
  std::condition_variable returned_;
  std::vector<PGconn*> idle_;
  int open_ = 0;  // idle + leased
};

}  // namespace handshape::lexicon_detail
