// `handshape lexicon copy FROM TO` as a user runs it: a file to a PostgreSQL
// database and back without loss (both exported and compared), and its
// refusals: a source that does not exist, a target that is not empty; and
// `handshape studio --db` naming a PostgreSQL server that is down; and
// `handshape lexicon user`, the accounts of either backend.
#include "handshape/lexicon/lexicon.h"
#include "handshape/lexicon/lexicon_exchange.h"
#include "handshape/notation/notation.h"

#include <gtest/gtest.h>

#include "lexicon/lexicon_backends.h"
#include "support/run_command.h"
#include <string>

namespace handshape {
namespace {

using testing::runCommand;
using testing::shellQuote;
using testing::TestBackend;
using testing::TestStorage;

const std::string kCli = HANDSHAPE_CLI;

std::string exportJson(const std::string& location) {
  return lexiconToJson(Lexicon::open({.path = location}).value().exportAll().value()).dump();
}

TEST(CliLexiconCopy, AFileToAServerAndBackExportsTheSame) {
  TestStorage files(TestBackend::Sqlite), servers(TestBackend::Postgres);
  const std::string source = files.fresh(), back = files.fresh();
  const std::string server = servers.fresh();
  {
    Lexicon l = Lexicon::open({.path = source}).value();
    SignContent c;
    c.gloss = "MOTHER";
    c.notes = "thumb on the chin, \"5\" hand";
    c.dominant.controls.finger(Finger::Index).spread = -20.125;
    const std::int64_t id = l.createSign(c).value().sign_id;
    c.gloss = "MOM";
    ASSERT_TRUE(l.reviseSign(id, c).ok());
    ASSERT_TRUE(l.deleteSign(id, "ana").ok());
  }
  const auto up =
      runCommand(kCli + " lexicon copy " + shellQuote(source) + " " + shellQuote(server));
  ASSERT_EQ(up.exit_code, 0) << up.err;
  EXPECT_NE(up.out.find("Copied 1 signs (3 revisions)"), std::string::npos) << up.out;
  const auto down =
      runCommand(kCli + " lexicon copy " + shellQuote(server) + " " + shellQuote(back));
  ASSERT_EQ(down.exit_code, 0) << down.err;
  EXPECT_EQ(exportJson(server), exportJson(source));
  EXPECT_EQ(exportJson(back), exportJson(source));

  // Into a lexicon that has signs: refused, and it is left as it was.
  const auto again =
      runCommand(kCli + " lexicon copy " + shellQuote(source) + " " + shellQuote(back));
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("already has 1 signs"), std::string::npos) << again.err;
  EXPECT_EQ(exportJson(back), exportJson(source));
}

// `handshape lexicon find`: the signs with every given notation feature.
TEST(CliLexiconFind, FindsSignsByNotationFeature) {
  TestStorage files(TestBackend::Sqlite);
  const std::string db = files.fresh();
  {
    Lexicon l = Lexicon::open({.path = db}).value();
    for (auto [gloss, base] :
         {std::pair{"VICTORY", BaseForm::Finger23Spread}, std::pair{"UNCLE", BaseForm::Finger23},
          std::pair{"BOOK", BaseForm::FlatHand}}) {
      SignContent c;
      c.gloss = gloss;
      HamNoSysHandshape h;
      h.base = base;
      c.dominant.controls = canonicalControls(h);
      ASSERT_TRUE(l.createSign(c).ok());
    }
  }
  const auto v = runCommand(kCli + " lexicon find --db " + shellQuote(db) +
                            " --selected-fingers im --spread yes");
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_EQ(v.out, "1\t1\tVICTORY\thamfinger23spread\n");
  const auto im =
      runCommand(kCli + " lexicon find --db " + shellQuote(db) + " --selected-fingers im --json");
  ASSERT_EQ(im.exit_code, 0) << im.err;
  const nlohmann::json found = nlohmann::json::parse(im.out);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0]["gloss"], "VICTORY");
  EXPECT_EQ(found[1]["gloss"], "UNCLE");
  EXPECT_EQ(found[1]["notation"]["base_form"], "finger23");
  const auto typo =
      runCommand(kCli + " lexicon find --db " + shellQuote(db) + " --base-form finger23spred");
  EXPECT_EQ(typo.exit_code, 1);
  EXPECT_NE(typo.err.find("base_form: unknown value 'finger23spred'"), std::string::npos)
      << typo.err;
  const auto none = runCommand(kCli + " lexicon find --db " + shellQuote(db));
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.err.find("at least one feature"), std::string::npos) << none.err;
}

TEST(CliLexiconCopy, ASourceThatDoesNotExistIsNeverCreated) {
  TestStorage files(TestBackend::Sqlite);
  const std::string missing = files.fresh(), target = files.fresh();
  const auto r =
      runCommand(kCli + " lexicon copy " + shellQuote(missing) + " " + shellQuote(target));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("source: lexicon " + missing + ": no such file"), std::string::npos)
      << r.err;
  const auto password = runCommand(kCli + " lexicon copy 'host=127.0.0.1 port=1 password=secret' " +
                                   shellQuote(target));
  EXPECT_EQ(password.exit_code, 1);
  EXPECT_NE(password.err.find("cannot connect"), std::string::npos) << password.err;
  EXPECT_EQ(password.err.find("secret"), std::string::npos) << password.err;
}

TEST(CliStudioPostgres, AServerThatIsDownIsAnErrorWithoutThePassword) {
  const auto r = runCommand(kCli +
                            " studio --port 0 --db-connections 2 --db "
                            "'host=127.0.0.1 port=1 dbname=signs password=secret'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("Error loading postgresql host=127.0.0.1 port=1 dbname=signs"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("cannot connect"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("secret"), std::string::npos) << r.err;
}

TEST(CliLexiconUser, AnAdminAddsUsersAndSetsRolesWithThePasswordFromStandardInput) {
  for (TestBackend backend : {TestBackend::Sqlite, TestBackend::Postgres}) {
    TestStorage storage(backend);
    const std::string db = " --db " + shellQuote(storage.fresh());
    const auto add =
        runCommand(kCli + " lexicon user add Root --role admin" + db, "root password\n");
    ASSERT_EQ(add.exit_code, 0) << add.err;
    EXPECT_EQ(add.out, "root\tadmin\n");
    EXPECT_EQ(runCommand(kCli + " lexicon user add ana" + db, "ana password\n").exit_code, 0);
    const auto taken = runCommand(kCli + " lexicon user add ANA" + db, "other password\n");
    EXPECT_EQ(taken.exit_code, 1);
    EXPECT_NE(taken.err.find("already exists"), std::string::npos) << taken.err;
    const auto short_password = runCommand(kCli + " lexicon user add bo" + db, "short\n");
    EXPECT_EQ(short_password.exit_code, 1);
    EXPECT_NE(short_password.err.find("password: shorter than 8"), std::string::npos)
        << short_password.err;
    const auto role = runCommand(kCli + " lexicon user role ana reviewer" + db);
    ASSERT_EQ(role.exit_code, 0) << role.err;
    const auto last_admin = runCommand(kCli + " lexicon user role root transcriber" + db);
    EXPECT_EQ(last_admin.exit_code, 1);
    EXPECT_NE(last_admin.err.find("only enabled admin"), std::string::npos) << last_admin.err;
    const auto list = runCommand(kCli + " lexicon user list" + db);
    ASSERT_EQ(list.exit_code, 0) << list.err;
    EXPECT_EQ(list.out, "ana\treviewer\nroot\tadmin\n");
    ASSERT_EQ(runCommand(kCli + " lexicon user disable ana" + db).exit_code, 0);
    EXPECT_EQ(runCommand(kCli + " lexicon user list" + db).out,
              "ana\treviewer\tdisabled\nroot\tadmin\n");
  }
}

TEST(CliLexiconUser, OnlyAddCreatesALexicon) {
  TestStorage files(TestBackend::Sqlite);
  const std::string missing = files.fresh();
  const auto r = runCommand(kCli + " lexicon user list --db " + shellQuote(missing));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace handshape
