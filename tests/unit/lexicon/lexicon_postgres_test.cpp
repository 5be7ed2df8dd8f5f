// What only the PostgreSQL backend has: choosing it by location, connection
// strings and servers that are wrong or down, the connection pool, many
// studios writing one database, and concurrent migration. Plus imports that
// keep sign ids (a copy), on both backends.
#include "handshape/lexicon/lexicon.h"
#include "handshape/lexicon/lexicon_exchange.h"

#include <gtest/gtest.h>

#include "lexicon_backends.h"
#include <atomic>
#include <libpq-fe.h>
#include <string>
#include <thread>
#include <vector>

namespace handshape {
namespace {

using testing::BackendName;
using testing::RawDb;
using testing::TestBackend;
using testing::TestStorage;

SignContent sign(const std::string& gloss) {
  SignContent c;
  c.gloss = gloss;
  return c;
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

TEST(LexiconBackendSelection, UrisAndKeyValueStringsArePostgresPathsAreSqlite) {
  EXPECT_EQ(lexiconBackendOf("postgresql://ana@db.lab/signs"), LexiconBackend::Postgres);
  EXPECT_EQ(lexiconBackendOf("postgres://db.lab:5433/signs"), LexiconBackend::Postgres);
  EXPECT_EQ(lexiconBackendOf("host=db.lab dbname=signs"), LexiconBackend::Postgres);
  EXPECT_EQ(lexiconBackendOf(" dbname = signs"), LexiconBackend::Postgres);
  EXPECT_EQ(lexiconBackendOf("handshape-lexicon.sqlite"), LexiconBackend::Sqlite);
  EXPECT_EQ(lexiconBackendOf("/srv/lab/signs.sqlite"), LexiconBackend::Sqlite);
  EXPECT_EQ(lexiconBackendOf("./dbname=odd.sqlite"), LexiconBackend::Sqlite);
  EXPECT_EQ(lexiconBackendOf("postgresql.sqlite"), LexiconBackend::Sqlite);
  EXPECT_EQ(lexiconBackendOf(""), LexiconBackend::Sqlite);
}

TEST(LexiconPostgres, ABadConnectionStringIsNamedWithoutAnyPassword) {
  LexiconResult<Lexicon> l = Lexicon::open({.path = "host=x password=secret dbname"});
  ASSERT_FALSE(l.ok());
  EXPECT_EQ(l.kind(), LexiconErrorKind::BadInput);
  EXPECT_TRUE(contains(l.error(), "bad PostgreSQL connection string")) << l.error();
  EXPECT_FALSE(contains(l.error(), "secret")) << l.error();
  LexiconResult<Lexicon> u = Lexicon::open({.path = "postgresql://a:secret@host:notaport/db"});
  ASSERT_FALSE(u.ok());
  EXPECT_TRUE(contains(u.error(), "\"notaport\" for connection option \"port\"")) << u.error();
  EXPECT_FALSE(contains(u.error(), "secret")) << u.error();
}

TEST(LexiconPostgres, AServerThatIsDownIsAClearErrorNamingIt) {
  // Port 1 on loopback: nothing listens, the connection is refused at once.
  LexiconResult<Lexicon> l = Lexicon::open(
      {.path = "host=127.0.0.1 port=1 dbname=signs user=ana password=secret connect_timeout=5"});
  ASSERT_FALSE(l.ok());
  EXPECT_EQ(l.kind(), LexiconErrorKind::Unavailable);  // the studio's 503: try again later
  EXPECT_TRUE(contains(l.error(), "host=127.0.0.1 port=1 dbname=signs user=ana")) << l.error();
  EXPECT_TRUE(contains(l.error(), "cannot connect")) << l.error();
  EXPECT_FALSE(contains(l.error(), "secret")) << l.error();
}

// The URI form of the test database's connection string.
std::string asUri(const std::string& conninfo) {
  char* error = nullptr;
  PQconninfoOption* options = PQconninfoParse(conninfo.c_str(), &error);
  EXPECT_NE(options, nullptr) << (error ? error : "");
  std::string host, port, user, dbname;
  for (PQconninfoOption* o = options; o && o->keyword; ++o) {
    const std::string k = o->keyword, v = o->val ? o->val : "";
    if (k == "host") host = v;
    if (k == "port") port = v;
    if (k == "user") user = v;
    if (k == "dbname") dbname = v;
  }
  PQconninfoFree(options);
  return "postgresql://" + user + "@" + host + ":" + port + "/" + dbname;
}

class LexiconPostgresServer : public ::testing::Test {
 protected:
  TestStorage storage{TestBackend::Postgres};
};

TEST_F(LexiconPostgresServer, AUriSelectsTheSameDatabase) {
  const std::string conninfo = storage.fresh();
  { ASSERT_TRUE(Lexicon::open({.path = conninfo}).value().createSign(sign("URI")).ok()); }
  const std::string uri = asUri(conninfo);
  ASSERT_EQ(lexiconBackendOf(uri), LexiconBackend::Postgres);
  LexiconResult<Lexicon> l = Lexicon::open({.path = uri});
  ASSERT_TRUE(l.ok()) << l.error();
  EXPECT_EQ(l.value().findByGloss({.text = "uri"}).value().size(), 1u);
}

TEST_F(LexiconPostgresServer, RefusesADatabaseThatIsNotALexiconOrNotUtf8) {
  const std::string other = storage.fresh();
  ASSERT_TRUE(RawDb::open(other)->exec("CREATE TABLE signs (name TEXT)"));
  LexiconResult<Lexicon> l = Lexicon::open({.path = other});
  ASSERT_FALSE(l.ok());
  EXPECT_TRUE(contains(l.error(), "not a lexicon")) << l.error();

  LexiconResult<Lexicon> ascii = Lexicon::open({.path = storage.fresh("SQL_ASCII")});
  ASSERT_FALSE(ascii.ok());
  EXPECT_TRUE(contains(ascii.error(), "needs UTF8")) << ascii.error();
}

TEST_F(LexiconPostgresServer, StudiosStartingTogetherOnANewDatabaseMigrateItOnce) {
  const std::string db = storage.fresh();
  constexpr int kStudios = 6;
  std::atomic<int> opened{0};
  std::vector<std::thread> threads;
  for (int i = 0; i < kStudios; ++i)
    threads.emplace_back([&] {
      LexiconResult<Lexicon> l = Lexicon::open({.path = db});
      EXPECT_TRUE(l.ok()) << l.error();
      if (l) ++opened;
    });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(opened.load(), kStudios);
  EXPECT_EQ(RawDb::open(db)->schemaVersion(), Lexicon::schemaVersion());
}

TEST_F(LexiconPostgresServer, ManyStudiosSavingOnTopOfOneRevisionExactlyOneWins) {
  const std::string db = storage.fresh();
  constexpr int kStudios = 4;
  constexpr int kThreadsEach = 4;
  std::vector<Lexicon> studios;
  for (int i = 0; i < kStudios; ++i)
    studios.push_back(Lexicon::open({.path = db, .pool_size = kThreadsEach}).value());
  for (int round = 0; round < 5; ++round) {
    const std::int64_t id = studios[0].createSign(sign("CONTESTED")).value().sign_id;
    std::atomic<int> won{0}, refused{0}, other{0};
    std::atomic<bool> go{false};
    std::vector<std::thread> threads;
    for (int s = 0; s < kStudios; ++s)
      for (int t = 0; t < kThreadsEach; ++t)
        threads.emplace_back([&, s, t] {
          while (!go) std::this_thread::yield();
          LexiconResult<Revision> r = studios[static_cast<std::size_t>(s)].reviseSign(
              id, sign("BY " + std::to_string(s) + "/" + std::to_string(t)), 1);
          if (r)
            ++won;
          else if (r.kind() == LexiconErrorKind::Conflict)
            ++refused;
          else
            ++other;
        });
    go = true;
    for (std::thread& t : threads) t.join();
    EXPECT_EQ(won.load(), 1) << "round " << round;
    EXPECT_EQ(refused.load(), kStudios * kThreadsEach - 1);
    EXPECT_EQ(other.load(), 0);
    EXPECT_EQ(studios[1].history(id).value().size(), 2u);
  }
}

TEST_F(LexiconPostgresServer, ManyStudiosWritingAtOnceLoseNothing) {
  const std::string db = storage.fresh();
  constexpr int kStudios = 3;
  constexpr int kThreadsEach = 4;
  constexpr int kEach = 10;
  std::vector<Lexicon> studios;
  for (int i = 0; i < kStudios; ++i)
    studios.push_back(Lexicon::open({.path = db, .pool_size = 3}).value());
  const std::int64_t shared = studios[0].createSign(sign("SHARED")).value().sign_id;
  std::vector<std::thread> threads;
  for (int s = 0; s < kStudios; ++s)
    for (int t = 0; t < kThreadsEach; ++t)
      threads.emplace_back([&, s] {
        Lexicon& l = studios[static_cast<std::size_t>(s)];
        for (int i = 0; i < kEach; ++i) {
          LexiconResult<Revision> r = l.reviseSign(shared, sign("SHARED"));
          EXPECT_TRUE(r.ok()) << r.error();
          EXPECT_TRUE(l.createSign(sign("NEW")).ok());
          EXPECT_TRUE(l.findByGloss({.text = "new"}).ok());
        }
      });
  for (std::thread& t : threads) t.join();
  constexpr int kWriters = kStudios * kThreadsEach;
  const std::vector<Revision> history = studios[2].history(shared).value();
  ASSERT_EQ(history.size(), 1u + kWriters * kEach);
  for (std::size_t k = 0; k < history.size(); ++k)
    EXPECT_EQ(history[k].number, static_cast<int>(k) + 1) << "no number handed out twice";
  EXPECT_EQ(studios[1].signCount().value(), 1 + kWriters * kEach);
}

TEST_F(LexiconPostgresServer, WritesStayCorrectWhateverTheServersDefaultIsolation) {
  const std::string db = storage.fresh();
  // A database configured for REPEATABLE READ: a writer that read its
  // snapshot before the row lock would miss the revision it waited for.
  const std::string name = db.substr(db.rfind("dbname=") + 7);
  ASSERT_TRUE(RawDb::open(db)->exec("ALTER DATABASE " + name +
                                    " SET default_transaction_isolation = 'repeatable read'"));
  Lexicon l = Lexicon::open({.path = db, .pool_size = 6}).value();
  const std::int64_t shared = l.createSign(sign("SHARED")).value().sign_id;
  std::vector<std::thread> threads;
  for (int t = 0; t < 6; ++t)
    threads.emplace_back([&] {
      for (int i = 0; i < 10; ++i) {
        LexiconResult<Revision> r = l.reviseSign(shared, sign("SHARED"));
        EXPECT_TRUE(r.ok()) << r.error();
      }
    });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(l.history(shared).value().size(), 61u);
}

TEST_F(LexiconPostgresServer, ThePoolOpensAtMostItsSizeOfConnections) {
  const std::string db = storage.fresh();
  Lexicon l = Lexicon::open({.path = db, .pool_size = 2}).value();
  ASSERT_TRUE(l.createSign(sign("POOL")).ok());
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t)
    threads.emplace_back([&] {
      for (int i = 0; i < 20; ++i) EXPECT_TRUE(l.findByGloss({.text = "pool"}).ok());
    });
  for (std::thread& t : threads) t.join();
  std::unique_ptr<RawDb> raw = RawDb::open(db);
  // Idle pooled connections stay open, so this counts every one it opened.
  const int open =
      std::stoi(raw->scalar("SELECT count(*) FROM pg_stat_activity WHERE datname = "
                            "current_database() AND application_name = 'handshape'"));
  EXPECT_GE(open, 1);
  EXPECT_LE(open, 2);
}

TEST_F(LexiconPostgresServer, ConnectionsTheServerDroppedAreReplaced) {
  const std::string db = storage.fresh();
  Lexicon l = Lexicon::open({.path = db, .pool_size = 3}).value();
  const std::int64_t id = l.createSign(sign("SURVIVOR")).value().sign_id;
  // As a server restart or an administrator would: end every pooled connection.
  std::unique_ptr<RawDb> raw = RawDb::open(db);
  ASSERT_EQ(raw->scalar("SELECT count(pg_terminate_backend(pid)) > 0 FROM pg_stat_activity "
                        "WHERE datname = current_database() AND application_name = 'handshape'"),
            "t");
  LexiconResult<Revision> read = l.current(id);
  ASSERT_TRUE(read.ok()) << read.error();
  raw->scalar(
      "SELECT pg_terminate_backend(pid) FROM pg_stat_activity WHERE datname = "
      "current_database() AND application_name = 'handshape'");
  LexiconResult<Revision> write = l.reviseSign(id, sign("SURVIVOR 2"), 1);
  ASSERT_TRUE(write.ok()) << write.error();
  EXPECT_EQ(l.history(id).value().size(), 2u);
}

// A write waiting on a sign another session holds, whose own connection the
// server then ends (a restart, an administrator): Unavailable, not a storage
// failure, so the studio answers 503 and the client may try again.
TEST_F(LexiconPostgresServer, AConnectionLostMidWriteIsUnavailable) {
  const std::string db = storage.fresh();
  Lexicon l = Lexicon::open({.path = db, .busy_timeout_ms = 20000, .pool_size = 1}).value();
  const std::int64_t id = l.createSign(sign("HELD")).value().sign_id;
  std::unique_ptr<RawDb> holder = RawDb::open(db);
  ASSERT_TRUE(
      holder->exec("BEGIN; SELECT id FROM signs WHERE id = " + std::to_string(id) + " FOR UPDATE;"))
      << holder->error();
  std::atomic<bool> done{false};
  LexiconErrorKind kind = LexiconErrorKind::BadInput;
  std::string message;
  std::thread writer([&] {
    LexiconResult<Revision> r = l.reviseSign(id, sign("HELD 2"), 1);
    if (!r.ok()) {
      kind = r.kind();
      message = r.error();
    }
    done = true;
  });
  // Once the write waits on the lock, end the lexicon's connection.
  std::unique_ptr<RawDb> admin = RawDb::open(db);
  for (int i = 0; i < 200 && !done; ++i) {
    if (admin->scalar("SELECT count(*) FROM pg_stat_activity WHERE application_name = "
                      "'handshape' AND wait_event_type = 'Lock'") == "1") {
      admin->scalar(
          "SELECT pg_terminate_backend(pid) FROM pg_stat_activity WHERE "
          "application_name = 'handshape'");
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  writer.join();
  holder->exec("ROLLBACK;");
  EXPECT_EQ(kind, LexiconErrorKind::Unavailable) << message;
  EXPECT_TRUE(contains(message, "lost the connection")) << message;
  // Nothing was written, and the next call works on a new connection.
  EXPECT_EQ(l.history(id).value().size(), 1u);
}

// A statement that runs past statement_timeout is cancelled by the server:
// Busy (503), and the connection goes on serving.
TEST_F(LexiconPostgresServer, AStatementPastItsTimeoutIsCancelledAsBusy) {
  const std::string db = storage.fresh();
  Lexicon l =
      Lexicon::open(
          {.path = db, .busy_timeout_ms = 20000, .statement_timeout_ms = 300, .pool_size = 1})
          .value();
  const std::int64_t id = l.createSign(sign("SLOW")).value().sign_id;
  std::unique_ptr<RawDb> holder = RawDb::open(db);
  ASSERT_TRUE(
      holder->exec("BEGIN; SELECT id FROM signs WHERE id = " + std::to_string(id) + " FOR UPDATE;"))
      << holder->error();
  // The lock is held far longer than the statement may wait (lock_timeout is 20 s).
  LexiconResult<Revision> r = l.reviseSign(id, sign("SLOW 2"), 1);
  holder->exec("ROLLBACK;");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.kind(), LexiconErrorKind::Busy) << r.error();
  EXPECT_TRUE(contains(r.error(), "statement timeout")) << r.error();
  EXPECT_TRUE(l.reviseSign(id, sign("SLOW 2"), 1).ok());
}

class LexiconKeptIds : public ::testing::TestWithParam<TestBackend> {
 protected:
  TestStorage storage{GetParam()};
};

TEST_P(LexiconKeptIds, AnImportThatKeepsIdsKeepsThemAndNewSignsComeAfter) {
  Lexicon l = Lexicon::open({.path = storage.fresh()}).value();
  std::vector<SignHistory> signs;
  for (std::int64_t id : {5, 9}) {
    Revision r;
    r.number = 1;
    r.created_at = "2026-01-01T00:00:00.000Z";
    r.content = sign("KEPT " + std::to_string(id));
    signs.push_back({id, {r}});
  }
  ASSERT_EQ(l.importAll(signs, Lexicon::Ids::Keep).value(), 2);
  EXPECT_EQ(l.current(5).value().content.gloss, "KEPT 5");
  EXPECT_EQ(l.current(9).value().content.gloss, "KEPT 9");
  EXPECT_EQ(l.createSign(sign("NEXT")).value().sign_id, 10);
  // An id that is taken fails the whole import.
  signs[0].sign_id = 11;
  LexiconResult<int> again = l.importAll(signs, Lexicon::Ids::Keep);
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(l.signCount().value(), 3) << "sign 11 was rolled back with the rest";
  EXPECT_EQ(l.current(11).kind(), LexiconErrorKind::NotFound);
}

// Awkward content: quotes, line breaks, non-ASCII, every digit of a fraction,
// a left hand, optional hands, a restore, a tombstone, an id gap.
void fillForCopy(Lexicon& l) {
  SignContent a = sign("HELLO, \"WORLD\"");
  a.notes = "line one\nline two\r\nÄ, Ω, дом";
  a.transcriber = "Zoë";
  for (int i = 0; i < kControlCount; ++i)
    set(a.dominant.controls, static_cast<Control>(i), 1.0 / 3 + i * 7.1);
  a.dominant.side = Side::Left;
  const std::int64_t id = l.createSign(a).value().sign_id;
  SignContent b = a;
  b.non_dominant = Handshape{"b", Side::Right, {}};
  b.end = Handshape{};
  b.end->controls.finger(Finger::Pinky).hook = 99.99;
  ASSERT_TRUE(l.reviseSign(id, b).ok());
  ASSERT_TRUE(l.restoreRevision(id, 1, "reviewer").ok());
  const std::int64_t gone = l.createSign(sign("GONE")).value().sign_id;
  ASSERT_TRUE(l.deleteSign(gone, "x").ok());
  Revision far;
  far.number = 1;
  far.created_at = "2020-02-02T02:02:02.002Z";
  far.content = sign("FAR");
  ASSERT_TRUE(l.importAll({{40, {far}}}, Lexicon::Ids::Keep).ok());
}

std::string exportJson(const Lexicon& l) { return lexiconToJson(l.exportAll().value()).dump(); }

TEST(LexiconCopy, EveryDirectionBetweenFilesAndServersLosesNothing) {
  TestStorage files(TestBackend::Sqlite), servers(TestBackend::Postgres);
  const std::string file_a = files.fresh(), file_b = files.fresh();
  const std::string server_a = servers.fresh(), server_b = servers.fresh();
  {
    Lexicon source = Lexicon::open({.path = file_a}).value();
    fillForCopy(source);
  }
  const std::string original = exportJson(Lexicon::open({.path = file_a}).value());
  // file -> server -> server -> file: each copy exports exactly as its source.
  const std::pair<std::string, std::string> steps[] = {
      {file_a, server_a}, {server_a, server_b}, {server_b, file_b}};
  for (const auto& [from, to] : steps) {
    Lexicon source = Lexicon::open({.path = from, .create = false}).value();
    Lexicon target = Lexicon::open({.path = to}).value();
    LexiconResult<LexiconCopyReport> copied = copyLexicon(source, target);
    ASSERT_TRUE(copied.ok()) << copied.error();
    EXPECT_EQ(copied.value().signs, 3);
    EXPECT_EQ(copied.value().revisions, 6);
    EXPECT_EQ(exportJson(target), original) << lexiconDisplayName(to);
  }
  // Each copy goes on like the original: searchable, the next sign after the
  // highest id.
  for (const std::string& copy : {server_a, server_b, file_b}) {
    Lexicon l = Lexicon::open({.path = copy}).value();
    EXPECT_EQ(l.findByGloss({.text = "hello"}).value().size(), 1u) << lexiconDisplayName(copy);
    EXPECT_EQ(l.createSign(sign("AFTER")).value().sign_id, 41) << lexiconDisplayName(copy);
  }
}

TEST(LexiconCopy, RefusesATargetThatIsNotEmpty) {
  TestStorage files(TestBackend::Sqlite), servers(TestBackend::Postgres);
  Lexicon source = Lexicon::open({.path = files.fresh()}).value();
  ASSERT_TRUE(source.createSign(sign("ONE")).ok());
  Lexicon target = Lexicon::open({.path = servers.fresh()}).value();
  ASSERT_TRUE(target.createSign(sign("MINE")).ok());
  LexiconResult<LexiconCopyReport> copied = copyLexicon(source, target);
  ASSERT_FALSE(copied.ok());
  EXPECT_TRUE(contains(copied.error(), "already has 1 signs")) << copied.error();
  EXPECT_EQ(target.signCount().value(), 1);
}

INSTANTIATE_TEST_SUITE_P(Backends, LexiconKeptIds,
                         ::testing::Values(TestBackend::Sqlite, TestBackend::Postgres),
                         BackendName());

}  // namespace
}  // namespace handshape
