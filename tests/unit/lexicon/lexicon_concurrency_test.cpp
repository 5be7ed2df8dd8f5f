// Concurrent writers (threads on one Lexicon, and two Lexicons on one file or
// database) and all-or-nothing writes, against both backends.
#include "handshape/lexicon/lexicon.h"

#include <gtest/gtest.h>

#include "lexicon_backends.h"
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace handshape {
namespace {

using testing::BackendName;
using testing::RawDb;
using testing::TestBackend;
using testing::TestStorage;

class LexiconConcurrency : public testing::BackendTest {};
using LexiconAtomicity = LexiconConcurrency;

SignContent sign(const std::string& gloss) {
  SignContent c;
  c.gloss = gloss;
  return c;
}

// Every sign's revisions are numbered 1..n without gaps or duplicates.
void expectContiguousHistories(const Lexicon& l, std::size_t expected_revisions) {
  LexiconResult<std::vector<SignHistory>> all = l.exportAll();
  ASSERT_TRUE(all.ok()) << all.error();
  std::size_t total = 0;
  for (const SignHistory& s : all.value()) {
    for (std::size_t k = 0; k < s.revisions.size(); ++k)
      ASSERT_EQ(s.revisions[k].number, static_cast<int>(k) + 1) << "sign " << s.sign_id;
    total += s.revisions.size();
  }
  EXPECT_EQ(total, expected_revisions);
}

TEST_P(LexiconConcurrency, ThreadsSharingOneLexicon) {
  Lexicon l = Lexicon::open({.path = storage.fresh()}).value();
  const std::int64_t shared = l.createSign(sign("SHARED")).value().sign_id;
  constexpr int kThreads = 4;
  constexpr int kEach = 20;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < kEach; ++i) {
        EXPECT_TRUE(l.createSign(sign("T" + std::to_string(t) + "-" + std::to_string(i))).ok());
        EXPECT_TRUE(l.reviseSign(shared, sign("SHARED " + std::to_string(t))).ok());
        EXPECT_TRUE(l.findByGloss({.text = "t"}).ok());
      }
    });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(l.signCount().value(), 1 + kThreads * kEach);
  EXPECT_EQ(l.history(shared).value().size(), 1u + kThreads * kEach);
  expectContiguousHistories(l, 1 + 2 * kThreads * kEach);
}

TEST_P(LexiconConcurrency, TwoLexiconsOnOneDatabase) {
  const std::string path = storage.fresh();
  Lexicon a = Lexicon::open({.path = path}).value();
  Lexicon b = Lexicon::open({.path = path}).value();
  const std::int64_t shared = a.createSign(sign("SHARED")).value().sign_id;
  constexpr int kEach = 25;
  auto writer = [&](Lexicon& l, const std::string& who) {
    for (int i = 0; i < kEach; ++i) {
      LexiconResult<Revision> r = l.reviseSign(shared, sign(who + std::to_string(i)));
      EXPECT_TRUE(r.ok()) << r.error();
      EXPECT_TRUE(l.createSign(sign(who)).ok());
    }
  };
  std::thread ta(writer, std::ref(a), "A");
  std::thread tb(writer, std::ref(b), "B");
  ta.join();
  tb.join();
  // Each connection sees the other's writes.
  EXPECT_EQ(a.history(shared).value().size(), 1u + 2 * kEach);
  EXPECT_EQ(b.signCount().value(), 1 + 2 * kEach);
  std::set<int> numbers;
  for (const Revision& r : b.history(shared).value()) numbers.insert(r.number);
  EXPECT_EQ(numbers.size(), 1u + 2 * kEach) << "no revision number was handed out twice";
  expectContiguousHistories(a, 1 + 4 * kEach);
}

TEST_P(LexiconConcurrency, AWriterHeldTooLongIsReportedBusy) {
  const std::string path = storage.fresh();
  Lexicon l = Lexicon::open({.path = path, .busy_timeout_ms = 50}).value();
  const std::int64_t id = l.createSign(sign("HELD")).value().sign_id;
  std::unique_ptr<RawDb> other = RawDb::open(path);
  // SQLite: another program holds the file's write lock. PostgreSQL: another
  // client holds the sign's row lock, as a writer of that sign does.
  ASSERT_TRUE(other->exec(backend() == TestBackend::Sqlite
                              ? "BEGIN IMMEDIATE"
                              : "BEGIN; SELECT id FROM signs WHERE id = " + std::to_string(id) +
                                    " FOR UPDATE"))
      << other->error();
  LexiconResult<Revision> r = l.reviseSign(id, sign("WAIT"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.kind(), LexiconErrorKind::Busy) << r.error();
  // Readers are not blocked by the writer (WAL; MVCC).
  EXPECT_TRUE(l.findByGloss({}).ok());
  other->exec("ROLLBACK");
  EXPECT_TRUE(l.reviseSign(id, sign("WAIT")).ok());
  EXPECT_EQ(l.history(id).value().size(), 2u) << "the refused write left nothing";
}

TEST_P(LexiconAtomicity, AFailureHalfWayThroughAnImportWritesNothing) {
  const std::string path = storage.fresh();
  Lexicon l = Lexicon::open({.path = path}).value();
  ASSERT_TRUE(l.createSign(sign("EXISTING")).ok());
  // Make the storage fail on the second sign's row, as a full disk would.
  std::unique_ptr<RawDb> raw = RawDb::open(path);
  ASSERT_TRUE(raw->exec(
      backend() == TestBackend::Sqlite
          ? "CREATE TRIGGER boom BEFORE INSERT ON revisions WHEN NEW.gloss = 'BOOM' "
            "BEGIN SELECT RAISE(ABORT, 'simulated storage failure'); END"
          : "CREATE FUNCTION boom() RETURNS trigger LANGUAGE plpgsql AS $$ BEGIN "
            "IF NEW.gloss = 'BOOM' THEN RAISE EXCEPTION 'simulated storage failure'; END IF; "
            "RETURN NEW; END $$; CREATE TRIGGER boom BEFORE INSERT ON revisions "
            "FOR EACH ROW EXECUTE FUNCTION boom()"))
      << raw->error();
  std::vector<SignHistory> signs(3);
  const char* glosses[] = {"ONE", "BOOM", "THREE"};
  for (int i = 0; i < 3; ++i) {
    Revision r;
    r.number = 1;
    r.created_at = "2026-01-01T00:00:00.000Z";
    r.content = sign(glosses[i]);
    signs[static_cast<std::size_t>(i)].revisions.push_back(r);
  }
  LexiconResult<int> imported = l.importAll(signs);
  ASSERT_FALSE(imported.ok());
  EXPECT_EQ(imported.kind(), LexiconErrorKind::Storage);
  EXPECT_NE(imported.error().find("simulated storage failure"), std::string::npos);
  EXPECT_EQ(l.signCount().value(), 1) << "the first sign of the import was rolled back";
  EXPECT_TRUE(l.findByGloss({.text = "ONE"}).value().empty());

  // A bad revision anywhere refuses the whole import before writing.
  signs[1].revisions[0].content.gloss = "TWO";
  signs[2].revisions[0].number = 2;
  LexiconResult<int> bad = l.importAll(signs);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.kind(), LexiconErrorKind::BadInput);
  EXPECT_NE(bad.error().find("signs[2].revisions[0]"), std::string::npos) << bad.error();
  EXPECT_EQ(l.signCount().value(), 1);
  signs[2].revisions[0].number = 1;
  EXPECT_EQ(l.importAll(signs).value(), 3);
  EXPECT_EQ(l.signCount().value(), 4);
}

INSTANTIATE_TEST_SUITE_P(Backends, LexiconConcurrency,
                         ::testing::Values(TestBackend::Sqlite, TestBackend::Postgres),
                         BackendName());
INSTANTIATE_TEST_SUITE_P(Backends, LexiconAtomicity,
                         ::testing::Values(TestBackend::Sqlite, TestBackend::Postgres),
                         BackendName());

}  // namespace
}  // namespace handshape
