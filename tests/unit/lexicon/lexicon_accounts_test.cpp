// The lexicon's accounts (accounts.h; docs/studio.md, "Accounts"): users
// with Argon2id password hashes, sessions kept as token hashes that expire,
// roles, and append-only reviews; every test against both backends.
#include "handshape/lexicon/lexicon.h"

#include <gtest/gtest.h>

#include "lexicon_backends.h"
#include <memory>
#include <string>

namespace handshape {
namespace {

using testing::BackendName;
using testing::RawDb;
using testing::TestBackend;
using testing::TestStorage;

// libsodium's crypto_pwhash_OPSLIMIT_MIN and MEMLIMIT_MIN: fast hashes for
// tests (the default is the interactive cost, checked below).
constexpr PasswordHashing kFastHashing{1, 8192};

// A clock the test moves: 2026-01-01T00:00:00.000Z plus *seconds.
struct TestClock {
  std::shared_ptr<std::int64_t> seconds = std::make_shared<std::int64_t>(0);
  std::function<std::string()> function() const {
    return [s = seconds] {
      const std::int64_t t = *s;
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "2026-01-%02dT%02d:%02d:%02d.000Z",
                    static_cast<int>(1 + t / 86400), static_cast<int>(t / 3600 % 24),
                    static_cast<int>(t / 60 % 60), static_cast<int>(t % 60));
      return std::string(buffer);
    };
  }
};

class LexiconAccounts : public ::testing::TestWithParam<TestBackend> {
 protected:
  Lexicon open(const std::string& path, PasswordHashing hashing = kFastHashing) {
    LexiconResult<Lexicon> l = Lexicon::open({.path = path,
                                              .clock = clock.function(),
                                              .password_hashing = hashing,
                                              .session_seconds = 3600});
    if (!l) ADD_FAILURE() << l.error();
    return std::move(l).value();
  }
  TestStorage storage{GetParam()};
  TestClock clock;
};

SignContent sign(const std::string& gloss) {
  SignContent c;
  c.gloss = gloss;
  c.transcriber = "ana";
  return c;
}

TEST_P(LexiconAccounts, UsersAreStoredWithAnArgon2idHashNeverThePassword) {
  const std::string path = storage.fresh();
  Lexicon l = open(path);
  LexiconResult<User> ana = l.createUser("Ana", "correct horse", Role::Reviewer);
  ASSERT_TRUE(ana.ok()) << ana.error();
  EXPECT_EQ(ana.value().name, "ana") << "names are folded to lower case";
  EXPECT_EQ(ana.value().role, Role::Reviewer);
  const std::string hash = RawDb::open(path)->scalar("SELECT password_hash FROM users");
  EXPECT_TRUE(hash.starts_with("$argon2id$")) << hash;
  EXPECT_EQ(hash.find("correct horse"), std::string::npos);

  EXPECT_EQ(l.createUser("ANA", "another one", Role::Admin).kind(), LexiconErrorKind::Conflict);
  LexiconResult<User> bad = l.createUser("ana smith", "long enough", Role::Admin);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.kind(), LexiconErrorKind::BadInput);
  EXPECT_NE(bad.error().find("user name"), std::string::npos) << bad.error();
  LexiconResult<User> short_password = l.createUser("bo", "short", Role::Admin);
  ASSERT_FALSE(short_password.ok());
  EXPECT_NE(short_password.error().find("password"), std::string::npos);

  ASSERT_TRUE(l.createUser("bo", "bo's password", Role::Transcriber).ok());
  LexiconResult<std::vector<User>> all = l.users();
  ASSERT_TRUE(all.ok()) << all.error();
  ASSERT_EQ(all.value().size(), 2u);
  EXPECT_EQ(all.value()[0].name, "ana");
  EXPECT_EQ(all.value()[1].name, "bo");
  EXPECT_EQ(l.user("nobody").kind(), LexiconErrorKind::NotFound);
}

TEST_P(LexiconAccounts, TheDefaultCostIsLibsodiumsInteractiveArgon2id) {
  const std::string path = storage.fresh();
  Lexicon l = open(path, PasswordHashing{});
  ASSERT_TRUE(l.createUser("ana", "correct horse", Role::Admin).ok());
  // OPSLIMIT_INTERACTIVE = 2 passes, MEMLIMIT_INTERACTIVE = 64 MiB.
  const std::string hash = RawDb::open(path)->scalar("SELECT password_hash FROM users");
  EXPECT_NE(hash.find("m=65536,t=2"), std::string::npos) << hash;
}

TEST_P(LexiconAccounts, SignInNeedsTheRightPasswordAndSaysNothingAboutWhichPartWasWrong) {
  Lexicon l = open(storage.fresh());
  ASSERT_TRUE(l.createUser("ana", "correct horse", Role::Transcriber).ok());
  LexiconResult<User> ok = l.authenticate("Ana", "correct horse");
  ASSERT_TRUE(ok.ok()) << ok.error();
  EXPECT_EQ(ok.value().name, "ana");

  LexiconResult<User> wrong = l.authenticate("ana", "wrong horse");
  LexiconResult<User> unknown = l.authenticate("nobody", "correct horse");
  LexiconResult<User> malformed = l.authenticate("not a name!", "correct horse");
  ASSERT_FALSE(wrong.ok());
  ASSERT_FALSE(unknown.ok());
  ASSERT_FALSE(malformed.ok());
  EXPECT_EQ(wrong.kind(), LexiconErrorKind::Unauthenticated);
  EXPECT_EQ(unknown.kind(), LexiconErrorKind::Unauthenticated);
  EXPECT_EQ(wrong.error(), unknown.error());
  EXPECT_EQ(wrong.error(), malformed.error());

  ASSERT_TRUE(l.createUser("root", "root's password", Role::Admin).ok());
  ASSERT_TRUE(l.setDisabled("ana", true).ok());
  LexiconResult<User> disabled = l.authenticate("ana", "correct horse");
  ASSERT_FALSE(disabled.ok());
  EXPECT_EQ(disabled.error(), wrong.error());
  ASSERT_TRUE(l.setDisabled("ana", false).ok());
  ASSERT_TRUE(l.setPassword("ana", "new horse!").ok());
  EXPECT_FALSE(l.authenticate("ana", "correct horse").ok());
  EXPECT_TRUE(l.authenticate("ana", "new horse!").ok());
}

TEST_P(LexiconAccounts, SessionsAreStoredAsHashesAndExpire) {
  const std::string path = storage.fresh();
  Lexicon l = open(path);
  const User ana = l.createUser("ana", "correct horse", Role::Reviewer).value();
  LexiconResult<Session> s = l.createSession(ana.id);
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_EQ(s.value().token.size(), 64u);
  EXPECT_NE(s.value().csrf_token, s.value().token);
  EXPECT_EQ(s.value().expires_at, "2026-01-01T01:00:00.000Z");
  std::unique_ptr<RawDb> raw = RawDb::open(path);
  EXPECT_EQ(raw->scalar("SELECT COUNT(*) FROM sessions"), "1");
  EXPECT_EQ(
      raw->scalar("SELECT COUNT(*) FROM sessions WHERE token_hash = '" + s.value().token + "'"),
      "0")
      << "the token itself is never stored";

  LexiconResult<Session> found = l.session(s.value().token);
  ASSERT_TRUE(found.ok()) << found.error();
  EXPECT_EQ(found.value().user.name, "ana");
  EXPECT_EQ(found.value().csrf_token, s.value().csrf_token);
  EXPECT_EQ(l.session(std::string(64, '0')).kind(), LexiconErrorKind::Unauthenticated);

  // The role is read afresh: a demotion takes effect in the open session.
  ASSERT_TRUE(l.setRole("ana", Role::Transcriber).ok());
  EXPECT_EQ(l.session(s.value().token).value().user.role, Role::Transcriber);

  *clock.seconds = 3599;
  EXPECT_TRUE(l.session(s.value().token).ok());
  *clock.seconds = 3600;
  EXPECT_EQ(l.session(s.value().token).kind(), LexiconErrorKind::Unauthenticated);
  // A new sign-in removes the expired sessions.
  const Session second = l.createSession(ana.id).value();
  EXPECT_EQ(raw->scalar("SELECT COUNT(*) FROM sessions"), "1");
  ASSERT_TRUE(l.deleteSession(second.token).ok());
  EXPECT_EQ(l.session(second.token).kind(), LexiconErrorKind::Unauthenticated);
}

TEST_P(LexiconAccounts, DisablingAUserOrChangingThePasswordEndsItsSessions) {
  Lexicon l = open(storage.fresh());
  ASSERT_TRUE(l.createUser("root", "root's password", Role::Admin).ok());
  const User ana = l.createUser("ana", "correct horse", Role::Transcriber).value();
  const Session one = l.createSession(ana.id).value();
  ASSERT_TRUE(l.setDisabled("ana", true).ok());
  EXPECT_FALSE(l.session(one.token).ok());
  EXPECT_FALSE(l.createSession(ana.id).ok()) << "a disabled user cannot sign in";
  ASSERT_TRUE(l.setDisabled("ana", false).ok());
  const Session two = l.createSession(ana.id).value();
  ASSERT_TRUE(l.setPassword("ana", "new horse!").ok());
  EXPECT_FALSE(l.session(two.token).ok());
}

TEST_P(LexiconAccounts, TheLastEnabledAdminCannotBeDemotedOrDisabled) {
  Lexicon l = open(storage.fresh());
  ASSERT_TRUE(l.createUser("root", "root's password", Role::Admin).ok());
  LexiconResult<User> demoted = l.setRole("root", Role::Reviewer);
  ASSERT_FALSE(demoted.ok());
  EXPECT_EQ(demoted.kind(), LexiconErrorKind::BadInput);
  EXPECT_NE(demoted.error().find("only enabled admin"), std::string::npos) << demoted.error();
  EXPECT_FALSE(l.setDisabled("root", true).ok());
  ASSERT_TRUE(l.createUser("second", "second password", Role::Transcriber).ok());
  ASSERT_TRUE(l.setRole("second", Role::Admin).ok());
  LexiconResult<User> now = l.setRole("root", Role::Reviewer);
  ASSERT_TRUE(now.ok()) << now.error();
  EXPECT_EQ(now.value().role, Role::Reviewer);
}

TEST_P(LexiconAccounts, ReviewersReviewRevisionsAndReviewsAreAppendOnly) {
  const std::string path = storage.fresh();
  Lexicon l = open(path);
  ASSERT_TRUE(l.createUser("ana", "correct horse", Role::Transcriber).ok());
  ASSERT_TRUE(l.createUser("rita", "rita's password", Role::Reviewer).ok());
  const Revision first = l.createSign(sign("HOUSE")).value();
  ASSERT_TRUE(l.reviseSign(first.sign_id, sign("HOME")).ok());

  LexiconResult<Review> by_transcriber =
      l.reviewRevision(first.sign_id, 1, "ana", Verdict::Approved, "");
  ASSERT_FALSE(by_transcriber.ok());
  EXPECT_EQ(by_transcriber.kind(), LexiconErrorKind::Forbidden);
  EXPECT_EQ(l.reviewRevision(first.sign_id, 2, "rita", Verdict::ChangesRequested, "").kind(),
            LexiconErrorKind::BadInput)
      << "asking for changes says which";
  EXPECT_EQ(l.reviewRevision(first.sign_id, 3, "rita", Verdict::Approved, "").kind(),
            LexiconErrorKind::NotFound);
  EXPECT_EQ(l.reviewRevision(first.sign_id, 1, "nobody", Verdict::Approved, "").kind(),
            LexiconErrorKind::NotFound);

  ASSERT_TRUE(l.reviewRevision(first.sign_id, 2, "rita", Verdict::ChangesRequested,
                               "the thumb is tucked, not extended")
                  .ok());
  LexiconResult<Review> approved =
      l.reviewRevision(first.sign_id, 1, "Rita", Verdict::Approved, "");
  ASSERT_TRUE(approved.ok()) << approved.error();
  EXPECT_EQ(approved.value().reviewer, "rita");

  LexiconResult<std::vector<Review>> all = l.reviews(first.sign_id);
  ASSERT_TRUE(all.ok()) << all.error();
  ASSERT_EQ(all.value().size(), 2u);
  EXPECT_EQ(all.value()[0].revision, 1);
  EXPECT_EQ(all.value()[0].verdict, Verdict::Approved);
  EXPECT_EQ(all.value()[1].revision, 2);
  EXPECT_EQ(all.value()[1].verdict, Verdict::ChangesRequested);
  EXPECT_EQ(all.value()[1].comment, "the thumb is tucked, not extended");
  EXPECT_EQ(all.value()[1].reviewer, "rita");

  std::unique_ptr<RawDb> raw = RawDb::open(path);
  EXPECT_FALSE(raw->exec("UPDATE reviews SET verdict = 'approved'"));
  EXPECT_FALSE(raw->exec("DELETE FROM reviews"));
  EXPECT_FALSE(raw->exec("DELETE FROM users"));
  EXPECT_EQ(raw->scalar("SELECT COUNT(*) FROM reviews"), "2");
}

TEST(LexiconAccountsPostgres, SignInSurvivesConnectionsTheServerDropped) {
  TestStorage storage(TestBackend::Postgres);
  const std::string db = storage.fresh();
  Lexicon l = Lexicon::open({.path = db, .pool_size = 3, .password_hashing = kFastHashing}).value();
  const User ana = l.createUser("ana", "correct horse", Role::Transcriber).value();
  // As a server restart or an administrator would: end every pooled
  // connection; the next writes (a sign-in's) find them dead at BEGIN.
  std::unique_ptr<RawDb> raw = RawDb::open(db);
  raw->scalar(
      "SELECT pg_terminate_backend(pid) FROM pg_stat_activity WHERE datname = "
      "current_database() AND application_name = 'handshape'");
  LexiconResult<Session> s = l.createSession(ana.id);
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_TRUE(l.session(s.value().token).ok());
}

INSTANTIATE_TEST_SUITE_P(Backends, LexiconAccounts,
                         ::testing::Values(TestBackend::Sqlite, TestBackend::Postgres),
                         BackendName());

}  // namespace
}  // namespace handshape
