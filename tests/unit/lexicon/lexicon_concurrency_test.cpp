// Concurrent writers (threads on one Lexicon, and two connections to one
// file) and all-or-nothing writes.
#include "handshape/lexicon/lexicon.h"

#include <gtest/gtest.h>

#include "support/temp_dir.h"
#include <set>
#include <sqlite3.h>
#include <string>
#include <thread>
#include <vector>

namespace handshape {
namespace {

using testing::TempDir;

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

TEST(LexiconConcurrency, ThreadsSharingOneLexicon) {
  TempDir dir;
  Lexicon l = Lexicon::open({.path = dir.file("lex.sqlite")}).value();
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

TEST(LexiconConcurrency, TwoConnectionsToOneFile) {
  TempDir dir;
  const std::string path = dir.file("lex.sqlite");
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

TEST(LexiconConcurrency, AWriterHeldTooLongIsReportedBusy) {
  TempDir dir;
  const std::string path = dir.file("lex.sqlite");
  Lexicon l = Lexicon::open({.path = path, .busy_timeout_ms = 50}).value();
  sqlite3* other = nullptr;
  sqlite3_open(path.c_str(), &other);
  ASSERT_EQ(sqlite3_exec(other, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
  LexiconResult<Revision> r = l.createSign(sign("WAIT"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.kind(), LexiconErrorKind::Busy) << r.error();
  // Readers are not blocked by the writer (WAL).
  EXPECT_TRUE(l.findByGloss({}).ok());
  sqlite3_exec(other, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(other);
  EXPECT_TRUE(l.createSign(sign("WAIT")).ok());
  EXPECT_EQ(l.signCount().value(), 1);
}

TEST(LexiconAtomicity, AFailureHalfWayThroughAnImportWritesNothing) {
  TempDir dir;
  const std::string path = dir.file("lex.sqlite");
  Lexicon l = Lexicon::open({.path = path}).value();
  ASSERT_TRUE(l.createSign(sign("EXISTING")).ok());
  // Make the storage fail on the second sign's row, as a full disk would.
  sqlite3* raw = nullptr;
  sqlite3_open(path.c_str(), &raw);
  ASSERT_EQ(sqlite3_exec(raw,
                         "CREATE TRIGGER boom BEFORE INSERT ON revisions WHEN NEW.gloss = 'BOOM' "
                         "BEGIN SELECT RAISE(ABORT, 'simulated storage failure'); END",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(raw);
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

}  // namespace
}  // namespace handshape
