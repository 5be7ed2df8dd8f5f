// The lexicon's notation (docs/notation.md, "In the lexicon"): migration 4
// computes every old revision's notation and changes nothing else, every
// write stores revisionNotation of the dominant hand, the search by feature,
// and the exports' notation fields; against both backends.
#include "handshape/lexicon/lexicon.h"
#include "handshape/lexicon/lexicon_exchange.h"
#include "handshape/model/hand_model.h"
#include "handshape/notation/notation.h"

#include <gtest/gtest.h>

#include "lexicon_backends.h"
#include <map>
#include <string>
#include <vector>

namespace handshape {
namespace {

using testing::BackendName;
using testing::RawDb;
using testing::TestBackend;
using testing::TestStorage;

class LexiconNotation : public testing::BackendTest {};

Lexicon openLexicon(const std::string& path) {
  LexiconResult<Lexicon> l = Lexicon::open({.path = path});
  if (!l) ADD_FAILURE() << l.error();
  return std::move(l).value();
}

// The controls of a HamNoSys form (its canonical pose, docs/notation.md).
Handshape shapeOf(BaseForm base, ThumbModifier thumb = ThumbModifier::None) {
  HamNoSysHandshape h;
  h.base = base;
  h.thumb = thumb;
  Handshape out;
  out.controls = canonicalControls(h);
  return out;
}

SignContent signWith(const std::string& gloss, const Handshape& dominant) {
  SignContent c;
  c.gloss = gloss;
  c.transcriber = "tester";
  c.dominant = dominant;
  return c;
}

std::string handshapeText(const Handshape& h) { return toJson(h).dump(); }

// The columns migrations 1-3 wrote, each row's as text: what migration 4
// must leave exactly as it was.
const char* kOldColumns[] = {"sign_id",      "number",    "created_at",    "transcriber",
                             "gloss",        "notes",     "deleted",       "dominant",
                             "non_dominant", "end_shape", "restored_from", "gloss_key"};

std::map<std::string, std::string> dumpRows(RawDb& raw, const std::vector<std::string>& ids) {
  std::map<std::string, std::string> out;
  for (const std::string& id : ids)
    for (const char* column : kOldColumns)
      out[id + "." + column] = raw.scalar(std::string("SELECT COALESCE(CAST(") + column +
                                          " AS TEXT), '<null>') FROM revisions WHERE id = " + id);
  return out;
}

TEST_P(LexiconNotation, AVersion3LexiconMigratesWithEveryRevisionIntactAndItsNotationComputed) {
  const std::string path = storage.fresh();
  const Handshape v = shapeOf(BaseForm::Finger23Spread);
  const Handshape flat = shapeOf(BaseForm::FlatHand);
  const Handshape fist = shapeOf(BaseForm::Fist, ThumbModifier::Across);
  std::vector<std::string> ids;
  std::map<std::string, std::string> before;
  {
    std::unique_ptr<RawDb> raw = RawDb::open(path);
    ASSERT_TRUE(raw->migrateTo(3));
    const std::string deleted_true = backend() == TestBackend::Sqlite ? "1" : "true";
    // Two signs as version 3 wrote them: a history of three revisions (a
    // restore among them), and a two-handed sign that was deleted.
    ASSERT_TRUE(raw->exec(
        "INSERT INTO signs (id, created_at) VALUES (3, '2026-01-01T00:00:00.000Z');"
        "INSERT INTO signs (id, created_at) VALUES (9, '2026-01-02T00:00:00.000Z');"
        "INSERT INTO revisions (sign_id, number, created_at, transcriber, gloss, gloss_key, "
        "dominant) VALUES (3, 1, '2026-01-01T00:00:00.000Z', 'a', 'Victory', 'victory', '" +
        handshapeText(v) +
        "');"
        "INSERT INTO revisions (sign_id, number, created_at, transcriber, gloss, gloss_key, "
        "notes, dominant) VALUES (3, 2, '2026-01-01T00:00:01.000Z', 'b', 'Flat', 'flat', "
        "'a note', '" +
        handshapeText(flat) +
        "');"
        "INSERT INTO revisions (sign_id, number, created_at, transcriber, gloss, gloss_key, "
        "dominant, restored_from) VALUES (3, 3, '2026-01-01T00:00:02.000Z', 'c', 'Victory', "
        "'victory', '" +
        handshapeText(v) +
        "', 1);"
        "INSERT INTO revisions (sign_id, number, created_at, transcriber, gloss, gloss_key, "
        "dominant, non_dominant, end_shape, deleted) VALUES (9, 1, '2026-01-02T00:00:00.000Z', "
        "'d', 'Fist', 'fist', '" +
        handshapeText(fist) + "', '" + handshapeText(flat) + "', '" + handshapeText(v) + "', " +
        deleted_true + ")"))
        << raw->error();
    for (const auto& [sign, number] :
         std::vector<std::pair<int, int>>{{3, 1}, {3, 2}, {3, 3}, {9, 1}})
      ids.push_back(raw->scalar("SELECT id FROM revisions WHERE sign_id = " + std::to_string(sign) +
                                " AND number = " + std::to_string(number)));
    before = dumpRows(*raw, ids);
  }
  Lexicon l = openLexicon(path);
  std::unique_ptr<RawDb> raw = RawDb::open(path);
  EXPECT_EQ(raw->schemaVersion(), 4);
  EXPECT_EQ(raw->scalar("SELECT COUNT(*) FROM revisions"), "4");
  EXPECT_EQ(dumpRows(*raw, ids), before);
  EXPECT_EQ(raw->scalar("SELECT COUNT(*) FROM revisions WHERE notation_base IS NULL OR "
                        "notation_hamnosys IS NULL OR notation_spread IS NULL"),
            "0");
  // Every revision's notation is notate() of its dominant hand's controls.
  for (std::int64_t sign : {3, 9}) {
    LexiconResult<std::vector<Revision>> history = l.history(sign);
    ASSERT_TRUE(history.ok()) << history.error();
    for (const Revision& r : history.value()) {
      const Notation n = notate(HandModel::standard(), r.content.dominant.controls);
      EXPECT_EQ(r.notation, revisionNotation(r.content.dominant));
      EXPECT_EQ(r.notation.hamnosys, hamNoSysText(n.hamnosys));
      EXPECT_EQ(r.notation.base_form, name(n.hamnosys.base));
      EXPECT_EQ(r.notation.selected_fingers, n.asl_lex.selected_fingers);
      EXPECT_EQ(r.notation.spread, n.asl_lex.spread);
      EXPECT_FALSE(r.notation.sigml.empty());
      // The non-dominant hand's text, for the two-handed sign only.
      ASSERT_EQ(r.non_dominant_sigml.has_value(), r.content.non_dominant.has_value());
      if (r.content.non_dominant) {
        EXPECT_EQ(*r.non_dominant_sigml, revisionNotation(*r.content.non_dominant).sigml);
        EXPECT_EQ(*r.non_dominant_hamnosys, revisionNotation(*r.content.non_dominant).hamnosys);
      }
    }
  }
  EXPECT_EQ(l.current(9).value().non_dominant_sigml, "hamflathand");
  EXPECT_FALSE(l.current(3).value().non_dominant_sigml.has_value());
  EXPECT_EQ(l.current(3).value().notation.base_form, "finger23spread");
  EXPECT_EQ(l.revision(3, 2).value().notation.base_form, "flathand");
  // The append-only rule is back after the backfill.
  EXPECT_FALSE(raw->exec("UPDATE revisions SET notation_base = 'fist'"));
}

TEST_P(LexiconNotation, EveryWriteStoresTheNotationOfTheDominantHand) {
  Lexicon l = openLexicon(storage.fresh());
  const Handshape v = shapeOf(BaseForm::Finger23Spread);
  LexiconResult<Revision> a = l.createSign(signWith("V", v));
  ASSERT_TRUE(a.ok()) << a.error();
  EXPECT_EQ(a.value().notation, revisionNotation(v));
  EXPECT_EQ(l.current(a.value().sign_id).value().notation, revisionNotation(v));
  const Handshape flat = shapeOf(BaseForm::FlatHand);
  ASSERT_TRUE(l.reviseSign(a.value().sign_id, signWith("B", flat)).ok());
  EXPECT_EQ(l.current(a.value().sign_id).value().notation.base_form, "flathand");
  ASSERT_TRUE(l.restoreRevision(a.value().sign_id, 1, "r").ok());
  EXPECT_EQ(l.current(a.value().sign_id).value().notation, revisionNotation(v));
  ASSERT_TRUE(l.deleteSign(a.value().sign_id, "r").ok());
  EXPECT_EQ(l.current(a.value().sign_id).value().notation, revisionNotation(v));
  EXPECT_FALSE(l.current(a.value().sign_id).value().non_dominant_sigml.has_value());
  // A two-handed sign: the non-dominant hand's text too.
  SignContent two = signWith("TWO", v);
  two.non_dominant = shapeOf(BaseForm::FlatHand);
  LexiconResult<Revision> b = l.createSign(two);
  ASSERT_TRUE(b.ok()) << b.error();
  const Revision stored = l.current(b.value().sign_id).value();
  EXPECT_EQ(stored.notation, revisionNotation(v));
  EXPECT_EQ(stored.non_dominant_sigml, revisionNotation(*two.non_dominant).sigml);
  EXPECT_EQ(stored.non_dominant_hamnosys, revisionNotation(*two.non_dominant).hamnosys);
}

TEST_P(LexiconNotation, FindsCurrentSignsByNotationFeature) {
  Lexicon l = openLexicon(storage.fresh());
  const Handshape v = shapeOf(BaseForm::Finger23Spread);
  const Handshape u = shapeOf(BaseForm::Finger23);
  const Handshape flat = shapeOf(BaseForm::FlatHand);
  ASSERT_EQ(revisionNotation(v).selected_fingers, "im");
  ASSERT_TRUE(revisionNotation(v).spread);
  ASSERT_EQ(revisionNotation(u).selected_fingers, "im");
  ASSERT_FALSE(revisionNotation(u).spread);
  const std::int64_t vs = l.createSign(signWith("V", v)).value().sign_id;
  const std::int64_t us = l.createSign(signWith("U", u)).value().sign_id;
  const std::int64_t bs = l.createSign(signWith("B", flat)).value().sign_id;
  // Was a V, is a flat hand now: only the current revision counts.
  const std::int64_t was_v = l.createSign(signWith("WAS-V", v)).value().sign_id;
  ASSERT_TRUE(l.reviseSign(was_v, signWith("WAS-V", flat)).ok());
  // A deleted V: found only with include_deleted.
  const std::int64_t gone = l.createSign(signWith("GONE", v)).value().sign_id;
  ASSERT_TRUE(l.deleteSign(gone, "x").ok());

  auto ids = [&](const NotationQuery& q) {
    LexiconResult<std::vector<Revision>> found = l.findByNotation(q);
    EXPECT_TRUE(found.ok()) << found.error();
    std::vector<std::int64_t> out;
    if (found)
      for (const Revision& r : found.value()) out.push_back(r.sign_id);
    return out;
  };
  NotationQuery spread_im;
  spread_im.selected_fingers = "im";
  spread_im.spread = true;
  EXPECT_EQ(ids(spread_im), std::vector<std::int64_t>{vs});
  NotationQuery im;
  im.selected_fingers = "im";
  EXPECT_EQ(ids(im), (std::vector<std::int64_t>{vs, us}));
  NotationQuery base;
  base.base_form = "finger23spread";
  EXPECT_EQ(ids(base), std::vector<std::int64_t>{vs});
  base.include_deleted = true;
  EXPECT_EQ(ids(base), (std::vector<std::int64_t>{vs, gone}));
  NotationQuery flat_q;
  flat_q.base_form = "flathand";
  EXPECT_EQ(ids(flat_q), (std::vector<std::int64_t>{bs, was_v}));
  flat_q.limit = 1;
  flat_q.offset = 1;
  EXPECT_EQ(ids(flat_q), std::vector<std::int64_t>{was_v});
  NotationQuery thumb;
  thumb.thumb = revisionNotation(v).thumb;
  thumb.base_form = "finger23spread";
  EXPECT_EQ(ids(thumb), std::vector<std::int64_t>{vs});
  thumb.thumb = revisionNotation(v).thumb == "across" ? "out" : "across";
  EXPECT_TRUE(ids(thumb).empty());

  NotationQuery typo;
  typo.base_form = "finger23spred";
  LexiconResult<std::vector<Revision>> bad = l.findByNotation(typo);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.kind(), LexiconErrorKind::BadInput);
  EXPECT_NE(bad.error().find("finger23spread"), std::string::npos) << bad.error();
  LexiconResult<std::vector<Revision>> none = l.findByNotation({});
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.kind(), LexiconErrorKind::BadInput);
}

TEST_P(LexiconNotation, ExportsCarryTheNotationAndImportsRecomputeIt) {
  Lexicon l = openLexicon(storage.fresh());
  const Handshape v = shapeOf(BaseForm::Finger23Spread);
  ASSERT_TRUE(l.createSign(signWith("V", v)).ok());
  const std::vector<SignHistory> all = l.exportAll().value();
  const nlohmann::json j = lexiconToJson(all);
  const nlohmann::json& n = j["signs"][0]["revisions"][0]["notation"];
  EXPECT_EQ(n["base_form"], "finger23spread");
  EXPECT_EQ(n["selected_fingers"], "im");
  EXPECT_EQ(n["spread"], true);
  EXPECT_EQ(n["hamnosys"], revisionNotation(v).hamnosys);
  EXPECT_EQ(n["sigml"], revisionNotation(v).sigml);
  EXPECT_TRUE(j["signs"][0]["revisions"][0]["non_dominant_notation"].is_null());
  const std::string csv = lexiconToCsv(all);
  EXPECT_NE(csv.find("notation.base_form"), std::string::npos);
  EXPECT_NE(csv.find(",finger23spread,"), std::string::npos);

  // An old export (no notation) and one whose notation was edited both
  // import with the notation computed from the controls.
  nlohmann::json old = j;
  old["signs"][0]["revisions"][0].erase("notation");
  nlohmann::json edited = j;
  edited["signs"][0]["revisions"][0]["notation"]["base_form"] = "fist";
  for (const nlohmann::json& file : {old, edited}) {
    Result<std::vector<SignHistory>> parsed = parseLexiconJson(file.dump());
    ASSERT_TRUE(parsed.ok()) << parsed.error();
    Lexicon copy = openLexicon(storage.fresh());
    ASSERT_TRUE(copy.importAll(parsed.value()).ok());
    EXPECT_EQ(copy.exportAll().value()[0].revisions[0].notation, revisionNotation(v));
  }
  // CSV: with the notation columns, and without them (an older export).
  std::string old_csv;
  {
    Result<std::vector<CsvRow>> rows = parseCsv(csv);
    ASSERT_TRUE(rows.ok()) << rows.error();
    for (const CsvRow& row : rows.value()) {
      std::string line;
      for (std::size_t c = 0; c < row.fields.size(); ++c)
        if (rows.value()[0].fields[c].find("notation.") == std::string::npos)
          line += (line.empty() ? "" : ",") + csvField(row.fields[c]);
      old_csv += line + "\r\n";
    }
  }
  ASSERT_EQ(old_csv.find("notation."), std::string::npos);
  for (const std::string& file : {csv, old_csv}) {
    Result<std::vector<SignHistory>> parsed = parseLexiconCsv(file);
    ASSERT_TRUE(parsed.ok()) << parsed.error();
    Lexicon copy = openLexicon(storage.fresh());
    ASSERT_TRUE(copy.importAll(parsed.value()).ok());
    EXPECT_EQ(copy.exportAll().value()[0].revisions[0].notation, revisionNotation(v));
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, LexiconNotation,
                         ::testing::Values(TestBackend::Sqlite, TestBackend::Postgres),
                         BackendName());

}  // namespace
}  // namespace handshape
