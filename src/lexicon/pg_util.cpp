#include "pg_util.h"

#include <chrono>
#include <utility>

namespace handshape::lexicon_detail {

PgResult pgExec(PGconn* conn, const std::string& sql, const std::vector<PgParam>& params) {
  // Without parameters, the simple protocol: it runs a script of several
  // statements (the migrations), which the extended protocol refuses.
  if (params.empty()) return PgResult(PQexec(conn, sql.c_str()));
  std::vector<const char*> values;
  values.reserve(params.size());
  for (const PgParam& p : params) values.push_back(p ? p->c_str() : nullptr);
  return PgResult(PQexecParams(conn, sql.c_str(), static_cast<int>(params.size()), nullptr,
                               values.data(), nullptr, nullptr, 0));
}

bool pgOk(const PgResult& r) {
  if (!r) return false;
  const ExecStatusType s = PQresultStatus(r.get());
  return s == PGRES_COMMAND_OK || s == PGRES_TUPLES_OK;
}

std::string pgState(const PgResult& r) {
  if (!r) return "";
  const char* s = PQresultErrorField(r.get(), PG_DIAG_SQLSTATE);
  return s ? s : "";
}

namespace {
std::string oneLine(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  for (char& c : text)
    if (c == '\n') c = ' ';
  return text;
}
}  // namespace

std::string pgMessage(PGconn* conn, const PgResult& r) {
  if (r) {
    const char* primary = PQresultErrorField(r.get(), PG_DIAG_MESSAGE_PRIMARY);
    if (primary && *primary) return oneLine(primary);
    const char* m = PQresultErrorMessage(r.get());
    if (m && *m) return oneLine(m);
  }
  return oneLine(conn ? PQerrorMessage(conn) : "no connection");
}

std::string pgDescribe(const std::string& conninfo) {
  char* error = nullptr;
  PQconninfoOption* options = PQconninfoParse(conninfo.c_str(), &error);
  PQfreemem(error);
  if (!options) return "";
  std::string out = "postgresql";
  for (const char* key : {"host", "hostaddr", "port", "dbname", "user"})
    for (PQconninfoOption* o = options; o->keyword; ++o)
      if (o->val && *o->val && std::string_view(o->keyword) == key)
        out += std::string(" ") + key + "=" + o->val;
  PQconninfoFree(options);
  return out;
}

LexiconResult<PGconn*> pgConnect(const std::string& conninfo, const std::string& name,
                                 const PgSessionSettings& session) {
  // Later keywords win over earlier ones: the connection string may set its
  // own timeout and application name, but the encoding is always UTF-8
  // (the lexicon's text is UTF-8, checked before it is written).
  const char* keys[] = {"connect_timeout", "application_name", "dbname", "client_encoding",
                        nullptr};
  const char* values[] = {"10", "handshape", conninfo.c_str(), "UTF8", nullptr};
  PGconn* conn = PQconnectdbParams(keys, values, 1);
  if (!conn) return LexiconError{LexiconErrorKind::Storage, "lexicon " + name + ": out of memory"};
  if (PQstatus(conn) != CONNECTION_OK) {
    std::string message = PQerrorMessage(conn);
    PQfinish(conn);
    return LexiconError{LexiconErrorKind::Unavailable,
                        "lexicon " + name + ": cannot connect: " + oneLine(message)};
  }
  for (const auto& [setting, ms] : {std::pair{"lock_timeout", session.lock_timeout_ms},
                                    std::pair{"statement_timeout", session.statement_timeout_ms}}) {
    const PgResult set = pgExec(conn, "SELECT set_config($1, $2, false)",
                                {std::string(setting), std::to_string(ms) + "ms"});
    if (!pgOk(set)) {
      std::string message = pgMessage(conn, set);
      PQfinish(conn);
      return LexiconError{LexiconErrorKind::Storage,
                          "lexicon " + name + ": setting " + setting + ": " + message};
    }
  }
  return conn;
}

PgPool::PgPool(std::string conninfo, std::string name, int size, int wait_ms,
               PgSessionSettings session)
    : conninfo_(std::move(conninfo)),
      name_(std::move(name)),
      size_(size),
      wait_ms_(wait_ms),
      session_(session) {}

PgPool::~PgPool() {
  HANDSHAPE_ASSERT(static_cast<int>(idle_.size()) == open_,
                   "a PostgreSQL lexicon destroyed while a call is using a connection");
  for (PGconn* c : idle_) PQfinish(c);
}

PgPool::Lease::~Lease() {
  if (conn_) pool_->giveBack(conn_);
}

void PgPool::giveBack(PGconn* conn) {
  const bool reusable =
      PQstatus(conn) == CONNECTION_OK && PQtransactionStatus(conn) == PQTRANS_IDLE;
  std::lock_guard lock(mutex_);
  if (reusable) {
    idle_.push_back(conn);
  } else {
    PQfinish(conn);
    --open_;
  }
  returned_.notify_one();
}

LexiconResult<PgPool::Lease> PgPool::acquire() {
  std::unique_lock lock(mutex_);
  const bool ready = returned_.wait_for(lock, std::chrono::milliseconds(wait_ms_),
                                        [&] { return !idle_.empty() || open_ < size_; });
  if (!ready)
    return LexiconError{LexiconErrorKind::Busy,
                        "lexicon " + name_ + ": all " + std::to_string(size_) +
                            " connections stayed in use for " + std::to_string(wait_ms_) + " ms"};
  if (!idle_.empty()) {
    PGconn* conn = idle_.back();
    idle_.pop_back();
    return Lease(this, conn, true);
  }
  ++open_;
  lock.unlock();  // connecting takes a round trip or more; others may go on
  LexiconResult<PGconn*> conn = pgConnect(conninfo_, name_, session_);
  if (!conn) {
    std::lock_guard relock(mutex_);
    --open_;
    returned_.notify_one();
    return conn.failure();
  }
  return Lease(this, conn.value(), false);
}

}  // namespace handshape::lexicon_detail
