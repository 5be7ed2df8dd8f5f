// The lexicon: migrations from an empty lexicon and from each older version,
// append-only revisions, restore, delete, search by gloss and by handshape,
// bad input and broken rows; every test against both backends (SQLite and
// PostgreSQL, lexicon_backends.h).
#include "handshape/lexicon/lexicon.h"

#include <gtest/gtest.h>

#include "lexicon_backends.h"
#include "migrations.h"
#include <atomic>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sqlite3.h>
#include <string>
#include <thread>
#include <vector>

namespace handshape {
namespace {

using testing::BackendName;
using testing::RawDb;
using testing::TestBackend;
using testing::TestStorage;

// A deterministic clock: 2026-01-01T00:00:00.000Z, then one second per call.
std::function<std::string()> countingClock() {
  auto n = std::make_shared<int>(0);
  return [n] {
    const int s = (*n)++;
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "2026-01-01T00:%02d:%02d.000Z", (s / 60) % 60, s % 60);
    return std::string(buffer);
  };
}

Lexicon openLexicon(const std::string& path) {
  LexiconResult<Lexicon> l = Lexicon::open({.path = path, .clock = countingClock()});
  if (!l) ADD_FAILURE() << l.error();
  return std::move(l).value();
}

SignContent sign(const std::string& gloss, double index_bend = 0) {
  SignContent c;
  c.gloss = gloss;
  c.transcriber = "tester";
  c.dominant.controls.finger(Finger::Index).bend = index_bend;
  return c;
}

HandshapeControls fist() {
  HandshapeControls c;
  for (Finger f : kFingers) {
    c.finger(f).bend = 90;
    c.finger(f).hook = 100;
  }
  c.thumb.bend = 60;
  return c;
}

// Every test gets fresh storage of the backend it is instantiated for.
class LexiconBackendTest : public testing::BackendTest {};

using LexiconMigrations = LexiconBackendTest;
using LexiconSchema = LexiconBackendTest;
using LexiconRevisions = LexiconBackendTest;
using LexiconSearch = LexiconBackendTest;
using LexiconInput = LexiconBackendTest;
using LexiconRows = LexiconBackendTest;

std::string rowIdOf(RawDb& raw, std::int64_t sign_id, int number) {
  return raw.scalar("SELECT id FROM revisions WHERE sign_id = " + std::to_string(sign_id) +
                    " AND number = " + std::to_string(number));
}

TEST_P(LexiconMigrations, AnEmptyLexiconBecomesTheLatestSchema) {
  const std::string path = storage.fresh();
  { Lexicon l = openLexicon(path); }
  std::unique_ptr<RawDb> raw = RawDb::open(path);
  EXPECT_EQ(raw->schemaVersion(), Lexicon::schemaVersion());
  if (backend() == TestBackend::Sqlite) {
    EXPECT_EQ(raw->scalar("PRAGMA journal_mode"), "wal");
    EXPECT_EQ(raw->scalar("SELECT COUNT(*) FROM sqlite_master WHERE name = 'current_revisions'"),
              "1");
  } else {
    EXPECT_EQ(raw->scalar("SELECT to_regclass('current_revisions') IS NOT NULL"), "t");
  }
  // Re-opening an up-to-date lexicon changes nothing.
  { Lexicon l = openLexicon(path); }
  EXPECT_EQ(raw->schemaVersion(), Lexicon::schemaVersion());
}

TEST_P(LexiconMigrations, EveryOlderVersionMigratesWithItsDataKept) {
  for (int from = 1; from < Lexicon::schemaVersion(); ++from) {
    const std::string path = storage.fresh();
    {
      std::unique_ptr<RawDb> raw = RawDb::open(path);
      ASSERT_TRUE(raw->migrateTo(from));
      ASSERT_EQ(raw->schemaVersion(), from);
      // A row as version `from` wrote it: migration 1's columns, and from
      // version 2 on the folded gloss.
      const bool has_key = from >= 2;
      ASSERT_TRUE(raw->exec(
          std::string("INSERT INTO signs (id, created_at) VALUES (7, '2020-01-01T00:00:00Z');"
                      "INSERT INTO revisions (sign_id, number, created_at, transcriber, "
                      "gloss, dominant") +
          (has_key ? ", gloss_key" : "") +
          ") VALUES (7, 1, '2020-01-01T00:00:00Z', 'old', "
          "'ÄRGER', '{\"index\": {\"bend\": 45}}'" +
          (has_key ? ", 'ärger'" : "") + ")"))
          << raw->error();
    }
    Lexicon l = openLexicon(path);
    LexiconResult<Revision> r = l.current(7);
    ASSERT_TRUE(r.ok()) << r.error();
    EXPECT_EQ(r.value().content.gloss, "ÄRGER");
    EXPECT_EQ(r.value().content.dominant.controls.finger(Finger::Index).bend, 45);
    EXPECT_FALSE(r.value().restored_from.has_value());
    // Migration 2 backfilled the folded gloss, so old rows are searchable.
    // Migration 3 (accounts) left the revision as it was and added no users.
    EXPECT_EQ(r.value().content.transcriber, "old");
    EXPECT_TRUE(l.users().value().empty());
    LexiconResult<std::vector<Revision>> found = l.findByGloss({.text = "ärg"});
    ASSERT_TRUE(found.ok()) << found.error();
    ASSERT_EQ(found.value().size(), 1u) << "from version " << from;
    // And new revisions append after the old one.
    LexiconResult<Revision> next = l.reviseSign(7, sign("ANGER"));
    ASSERT_TRUE(next.ok()) << next.error();
    EXPECT_EQ(next.value().number, 2);
  }
}

TEST_P(LexiconMigrations, RefusesALexiconFromANewerBuild) {
  const std::string newer = storage.fresh();
  { Lexicon l = openLexicon(newer); }
  RawDb::open(newer)->setSchemaVersion(Lexicon::schemaVersion() + 1);
  LexiconResult<Lexicon> l = Lexicon::open({.path = newer});
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.error().find("newer"), std::string::npos) << l.error();
}

TEST_P(LexiconMigrations, ASourceThatMustExistIsNeverCreated) {
  const std::string empty = storage.fresh();
  LexiconResult<Lexicon> l = Lexicon::open({.path = empty, .create = false});
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.error().find(backend() == TestBackend::Sqlite ? "no such file" : "not a lexicon"),
            std::string::npos)
      << l.error();
  { Lexicon made = openLexicon(empty); }
  EXPECT_TRUE(Lexicon::open({.path = empty, .create = false}).ok());
}

TEST(LexiconMigrationsSqlite, RefusesFilesThatAreNotLexicons) {
  testing::TempDir dir;
  const std::string garbage = dir.file("garbage.sqlite");
  std::ofstream(garbage) << "this is not an SQLite file, just some text that is long enough\n";
  LexiconResult<Lexicon> g = Lexicon::open({.path = garbage});
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.error().find("not a lexicon"), std::string::npos) << g.error();

  LexiconResult<Lexicon> missing_dir = Lexicon::open({.path = dir.file("no/such/dir/x.sqlite")});
  ASSERT_FALSE(missing_dir.ok());
  EXPECT_EQ(missing_dir.kind(), LexiconErrorKind::Storage);
}

TEST_P(LexiconSchema, RevisionsAreAppendOnlyForEveryClientOfTheDatabase) {
  const std::string path = storage.fresh();
  Lexicon l = openLexicon(path);
  ASSERT_TRUE(l.createSign(sign("HOUSE")).ok());
  std::unique_ptr<RawDb> raw = RawDb::open(path);
  EXPECT_FALSE(raw->exec("UPDATE revisions SET gloss = 'X'"));
  EXPECT_NE(raw->error().find("append-only"), std::string::npos) << raw->error();
  EXPECT_FALSE(raw->exec("DELETE FROM revisions"));
  EXPECT_FALSE(raw->exec("DELETE FROM signs"));
  if (backend() == TestBackend::Sqlite) {
    raw->exec("PRAGMA foreign_keys = ON");
  } else {
    EXPECT_FALSE(raw->exec("TRUNCATE revisions, signs"));
  }
  EXPECT_FALSE(
      raw->exec("INSERT INTO revisions (sign_id, number, created_at, gloss, dominant) "
                "VALUES (999, 1, 'x', 'ORPHAN', '{}')"))
      << "a revision must belong to a sign";
  EXPECT_EQ(l.current(1).value().content.gloss, "HOUSE");
}

TEST_P(LexiconRevisions, EverySaveIsANewRevisionAndNothingIsLost) {
  Lexicon l = openLexicon(storage.fresh());
  LexiconResult<Revision> first = l.createSign(sign("  MOTHER  ", 10));
  ASSERT_TRUE(first.ok()) << first.error();
  EXPECT_EQ(first.value().number, 1);
  EXPECT_EQ(first.value().content.gloss, "MOTHER") << "gloss is trimmed";
  const std::int64_t id = first.value().sign_id;
  ASSERT_TRUE(l.reviseSign(id, sign("MOTHER", 20)).ok());
  LexiconResult<Revision> third = l.reviseSign(id, sign("MOM", 30), 2);
  ASSERT_TRUE(third.ok()) << third.error();
  EXPECT_EQ(third.value().number, 3);

  LexiconResult<std::vector<Revision>> h = l.history(id);
  ASSERT_TRUE(h.ok()) << h.error();
  ASSERT_EQ(h.value().size(), 3u);
  const double bends[] = {10, 20, 30};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(h.value()[static_cast<std::size_t>(i)].number, i + 1);
    EXPECT_EQ(
        h.value()[static_cast<std::size_t>(i)].content.dominant.controls.finger(Finger::Index).bend,
        bends[i]);
  }
  EXPECT_LT(h.value()[0].created_at, h.value()[2].created_at);
  EXPECT_EQ(l.current(id).value().content.gloss, "MOM");
  EXPECT_EQ(l.revision(id, 1).value().content.gloss, "MOTHER");

  // Someone who edited revision 2 cannot silently overwrite revision 3.
  LexiconResult<Revision> stale = l.reviseSign(id, sign("MA"), 2);
  ASSERT_FALSE(stale.ok());
  EXPECT_EQ(stale.kind(), LexiconErrorKind::Conflict);
  EXPECT_EQ(l.history(id).value().size(), 3u);

  EXPECT_EQ(l.current(id + 100).kind(), LexiconErrorKind::NotFound);
  EXPECT_EQ(l.reviseSign(id + 100, sign("X")).kind(), LexiconErrorKind::NotFound);
  EXPECT_EQ(l.revision(id, 9).kind(), LexiconErrorKind::NotFound);
}

// The orientation needs no migration: a revision stores each hand as its
// handshape/1 JSON text, whose optional "orientation" block carries it
// (docs/file_formats.md). A revision written without one (every revision
// before the studio had wrist controls) reads as the citation form; one with
// an orientation comes back as saved, and the old revision stays as it was.
TEST_P(LexiconRevisions, TheOrientationIsKeptAndARevisionWithoutOneIsTheCitationForm) {
  const std::string path = storage.fresh();
  Lexicon l = openLexicon(path);
  // A revision saved without an orientation: its stored JSON has no
  // "orientation" block, as every revision before the wrist controls.
  LexiconResult<Revision> first = l.createSign(sign("HORSE"));
  ASSERT_TRUE(first.ok()) << first.error();
  const std::int64_t id = first.value().sign_id;
  {
    std::unique_ptr<RawDb> raw = RawDb::open(path);
    const std::string stored =
        raw->scalar("SELECT dominant FROM revisions WHERE sign_id = " + std::to_string(id));
    ASSERT_NE(stored.find("handshape/1"), std::string::npos) << stored << raw->error();
    EXPECT_EQ(stored.find("orientation"), std::string::npos) << stored;
  }
  LexiconResult<Revision> old = l.current(id);
  ASSERT_TRUE(old.ok()) << old.error();
  EXPECT_FALSE(old.value().content.dominant.orientation.has_value());
  EXPECT_TRUE(old.value().content.dominant.orientation.value_or(HandOrientation{}).isCitation());

  // H's orientation (fingers to the signer's left, palm back) with the wrist
  // bent, as the studio's wrist controls save it.
  SignContent h = sign("HORSE");
  h.dominant.orientation =
      makeOrientation(Vec3::UnitX(), -Vec3::UnitZ(), {.flexion = 12.5, .forearm_rotation = -40})
          .value();
  LexiconResult<Revision> saved = l.reviseSign(id, h, 1);
  ASSERT_TRUE(saved.ok()) << saved.error();
  LexiconResult<Revision> back = l.current(id);
  ASSERT_TRUE(back.ok()) << back.error();
  ASSERT_TRUE(back.value().content.dominant.orientation.has_value());
  EXPECT_EQ(*back.value().content.dominant.orientation, *h.dominant.orientation);
  // Every revision kept: the first still has none.
  LexiconResult<std::vector<Revision>> history = l.history(id);
  ASSERT_TRUE(history.ok()) << history.error();
  ASSERT_EQ(history.value().size(), 2u);
  EXPECT_FALSE(history.value()[0].content.dominant.orientation.has_value());
  EXPECT_TRUE(history.value()[1].content.dominant.orientation.has_value());
}

TEST_P(LexiconRevisions, RestoreAppendsACopyOfTheOldRevision) {
  Lexicon l = openLexicon(storage.fresh());
  SignContent original = sign("TREE", 15);
  original.notes = "forearm upright";
  original.non_dominant = Handshape{};
  original.non_dominant->controls.thumb.spread = 50;
  original.end = Handshape{"open", Side::Right, fist()};
  const std::int64_t id = l.createSign(original).value().sign_id;
  ASSERT_TRUE(l.reviseSign(id, sign("TREE", 80)).ok());

  LexiconResult<Revision> restored = l.restoreRevision(id, 1, "reviewer");
  ASSERT_TRUE(restored.ok()) << restored.error();
  EXPECT_EQ(restored.value().number, 3);
  EXPECT_EQ(restored.value().restored_from, 1);
  EXPECT_EQ(restored.value().content.transcriber, "reviewer");
  const Revision now = l.current(id).value();
  EXPECT_EQ(now.number, 3);
  SignContent expected = original;
  expected.transcriber = "reviewer";
  EXPECT_EQ(now.content, expected);
  EXPECT_EQ(l.revision(id, 2).value().content.dominant.controls.finger(Finger::Index).bend, 80)
      << "the revision restored over is kept";
  EXPECT_EQ(l.restoreRevision(id, 7, "x").kind(), LexiconErrorKind::NotFound);
}

TEST_P(LexiconRevisions, DeleteIsATombstoneThatCanBeRestored) {
  Lexicon l = openLexicon(storage.fresh());
  const std::int64_t id = l.createSign(sign("CAT")).value().sign_id;
  LexiconResult<Revision> gone = l.deleteSign(id, "editor");
  ASSERT_TRUE(gone.ok()) << gone.error();
  EXPECT_TRUE(gone.value().deleted);
  EXPECT_EQ(gone.value().content.gloss, "CAT");
  EXPECT_TRUE(l.findByGloss({.text = "cat"}).value().empty());
  EXPECT_EQ(l.findByGloss({.text = "cat", .include_deleted = true}).value().size(), 1u);
  EXPECT_TRUE(l.findByHandshape({}, 10).value().empty());
  EXPECT_EQ(l.deleteSign(id, "editor").kind(), LexiconErrorKind::Conflict);
  ASSERT_TRUE(l.restoreRevision(id, 1, "editor").ok());
  EXPECT_FALSE(l.current(id).value().deleted);
  EXPECT_EQ(l.findByGloss({.text = "CAT"}).value().size(), 1u);
}

TEST_P(LexiconSearch, GlossIsCaseInsensitivePrefixFirstThenSubstring) {
  Lexicon l = openLexicon(storage.fresh());
  for (const char* g : {"GRANDMOTHER", "MOTHER", "mother-in-law", "FATHER", "Ärger", "ΑΛΦΑ"})
    ASSERT_TRUE(l.createSign(sign(g)).ok());
  std::vector<std::string> glosses;
  for (const Revision& r : l.findByGloss({.text = "Mother"}).value())
    glosses.push_back(r.content.gloss);
  EXPECT_EQ(glosses, (std::vector<std::string>{"MOTHER", "mother-in-law", "GRANDMOTHER"}));
  EXPECT_EQ(l.findByGloss({.text = "ärger"}).value().size(), 1u);
  EXPECT_EQ(l.findByGloss({.text = "αλφ"}).value().size(), 1u);
  EXPECT_EQ(l.findByGloss({.text = ""}).value().size(), 6u) << "empty text lists every sign";
  EXPECT_EQ(l.findByGloss({.text = "%"}).value().size(), 0u) << "no LIKE wildcards";
  EXPECT_EQ(l.findByGloss({.text = "", .limit = 2}).value().size(), 2u);
  EXPECT_EQ(l.findByGloss({.text = "", .limit = 4, .offset = 4}).value().size(), 2u);
  EXPECT_EQ(l.findByGloss({.limit = 0}).kind(), LexiconErrorKind::BadInput);
  // Search sees the current revision only.
  const std::int64_t father = l.findByGloss({.text = "father"}).value().front().sign_id;
  ASSERT_TRUE(l.reviseSign(father, sign("DAD")).ok());
  EXPECT_TRUE(l.findByGloss({.text = "father"}).value().empty());
  EXPECT_EQ(foldGloss("ÀÉÎÕÜ ŁŒ Ÿ ДОМ"), "àéîõü łœ ÿ дом");
}

TEST_P(LexiconSearch, ByHandshapeFindsTheNearestCurrentSigns) {
  Lexicon l = openLexicon(storage.fresh());
  SignContent flat = sign("FLAT");
  SignContent closed = sign("CLOSED");
  closed.dominant.controls = fist();
  SignContent bent = sign("BENT", 60);
  SignContent left_flat = sign("FLAT-LEFT");
  left_flat.dominant.side = Side::Left;
  for (const SignContent* c : {&closed, &bent, &flat, &left_flat})
    ASSERT_TRUE(l.createSign(*c).ok());

  LexiconResult<std::vector<NearSign>> near = l.findByHandshape(HandshapeControls{}, 3);
  ASSERT_TRUE(near.ok()) << near.error();
  ASSERT_EQ(near.value().size(), 3u);
  EXPECT_EQ(near.value()[0].revision.content.gloss, "FLAT");
  EXPECT_EQ(near.value()[0].distance, 0.0);
  EXPECT_EQ(near.value()[1].revision.content.gloss, "FLAT-LEFT") << "the side does not matter";
  EXPECT_EQ(near.value()[2].revision.content.gloss, "BENT");
  EXPECT_GT(near.value()[2].distance, 0.0);
  EXPECT_EQ(l.findByHandshape(fist(), 1).value()[0].revision.content.gloss, "CLOSED");

  HandshapeControls bad;
  bad.thumb.ip = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(l.findByHandshape(bad, 3).kind(), LexiconErrorKind::BadInput);
}

TEST_P(LexiconSearch, AnotherMetricCanBePluggedIn) {
  // A metric that only looks at the thumb's spread.
  HandshapeMetric thumb_only = [](const HandshapeControls& a, const HandshapeControls& b) {
    return std::abs(a.thumb.spread - b.thumb.spread);
  };
  Lexicon l = Lexicon::open({.path = storage.fresh(), .metric = thumb_only}).value();
  SignContent a = sign("A", 90);  // index bent, thumb neutral
  SignContent b = sign("B");
  b.dominant.controls.thumb.spread = 80;
  ASSERT_TRUE(l.createSign(a).ok());
  ASSERT_TRUE(l.createSign(b).ok());
  EXPECT_EQ(l.findByHandshape(HandshapeControls{}, 1).value()[0].revision.content.gloss, "A");
}

TEST(LexiconMetric, LandmarkDistanceIsZeroForEqualShapesSymmetricAndGrowsWithChange) {
  const HandshapeControls neutral;
  HandshapeControls bent;
  bent.finger(Finger::Index).bend = 45;
  HandshapeControls more = bent;
  more.finger(Finger::Index).bend = 90;
  EXPECT_EQ(landmarkMeanDistanceMm(neutral, neutral), 0.0);
  EXPECT_DOUBLE_EQ(landmarkMeanDistanceMm(neutral, bent), landmarkMeanDistanceMm(bent, neutral));
  EXPECT_GT(landmarkMeanDistanceMm(neutral, more), landmarkMeanDistanceMm(neutral, bent));
  EXPECT_GT(landmarkMeanDistanceMm(neutral, bent), 0.5);
}

TEST_P(LexiconInput, BadContentIsRefusedWithTheFieldNamed) {
  Lexicon l = openLexicon(storage.fresh());
  auto refused = [&](const SignContent& c, const std::string& field) {
    LexiconResult<Revision> r = l.createSign(c);
    ASSERT_FALSE(r.ok()) << "accepted " << field;
    EXPECT_EQ(r.kind(), LexiconErrorKind::BadInput);
    EXPECT_NE(r.error().find(field), std::string::npos) << r.error();
  };
  refused(sign("   "), "gloss");
  refused(sign(std::string(kMaxGlossBytes + 1, 'A')), "gloss");
  refused(sign("BAD\xFFUTF8"), "gloss");
  SignContent notes = sign("X");
  notes.notes = std::string(kMaxNotesBytes + 1, 'n');
  refused(notes, "notes");
  SignContent nan = sign("X");
  nan.dominant.controls.finger(Finger::Ring).hook = std::numeric_limits<double>::infinity();
  refused(nan, "dominant.ring.hook");
  SignContent nd = sign("X");
  nd.non_dominant = Handshape{};
  nd.non_dominant->controls.thumb.mcp = std::numeric_limits<double>::quiet_NaN();
  refused(nd, "non_dominant.thumb.mcp");
  EXPECT_EQ(l.signCount().value(), 0) << "nothing half-written";
}

TEST_P(LexiconRows, ABrokenRowNamesTheTableRowAndColumn) {
  const std::string path = storage.fresh();
  Lexicon l = openLexicon(path);
  const std::int64_t id = l.createSign(sign("GOOD")).value().sign_id;
  std::unique_ptr<RawDb> raw = RawDb::open(path);
  ASSERT_TRUE(
      raw->exec("INSERT INTO revisions (sign_id, number, created_at, gloss, dominant) VALUES (" +
                std::to_string(id) + ", 2, 'x', 'BROKEN', '{\"index\": {\"bend\": \"lots\"}}')"))
      << raw->error();
  ASSERT_TRUE(
      raw->exec("INSERT INTO signs (id, created_at) VALUES (50, 'x');"
                "INSERT INTO revisions (sign_id, number, created_at, gloss, dominant) "
                "VALUES (50, 1, 'x', 'TYPE', '{}');"
                "INSERT INTO revisions (sign_id, number, created_at, gloss, dominant, "
                "non_dominant) VALUES (50, 2, 'x', 'TYPE', '{}', 'not json')"))
      << raw->error();
  const std::string row = rowIdOf(*raw, id, 2);
  LexiconResult<Revision> r = l.current(id);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.kind(), LexiconErrorKind::CorruptRow);
  EXPECT_NE(
      r.error().find("revisions row " + row + ", column dominant: index.bend: expected a number"),
      std::string::npos)
      << r.error();
  EXPECT_EQ(l.revision(id, 1).value().content.gloss, "GOOD") << "good rows stay readable";
  LexiconResult<Revision> nd = l.current(50);
  ASSERT_FALSE(nd.ok());
  EXPECT_NE(nd.error().find("column non_dominant"), std::string::npos) << nd.error();
  EXPECT_EQ(l.exportAll().kind(), LexiconErrorKind::CorruptRow);
}

#define HANDSHAPE_BOTH_BACKENDS(suite)                                                    \
  INSTANTIATE_TEST_SUITE_P(Backends, suite,                                               \
                           ::testing::Values(TestBackend::Sqlite, TestBackend::Postgres), \
                           BackendName())
HANDSHAPE_BOTH_BACKENDS(LexiconMigrations);
HANDSHAPE_BOTH_BACKENDS(LexiconSchema);
HANDSHAPE_BOTH_BACKENDS(LexiconRevisions);
HANDSHAPE_BOTH_BACKENDS(LexiconSearch);
HANDSHAPE_BOTH_BACKENDS(LexiconInput);
HANDSHAPE_BOTH_BACKENDS(LexiconRows);

}  // namespace
}  // namespace handshape
