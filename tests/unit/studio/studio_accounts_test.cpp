// The studio with accounts (docs/studio.md, "Accounts", "Security"), over
// HTTP: sign-in, the session cookie, the CSRF header on writes, the signed-in
// transcriber, roles, reviews in the history, expiry; and the single-user
// local mode without any of it.
#include "handshape/studio/studio_server.h"

#include <gtest/gtest.h>

#include "support/temp_dir.h"
#include <atomic>
#include <httplib.h>
#include <memory>
#include <string>

namespace handshape {
namespace {

using nlohmann::json;
using testing::TempDir;

// libsodium's minimum Argon2id cost, so that each sign-in is quick.
constexpr PasswordHashing kFastHashing{1, 8192};
constexpr std::int64_t kSessionSeconds = 3600;

class StudioAccounts : public ::testing::Test {
 protected:
  void SetUp() override { start(true); }

  void start(bool accounts) {
    server_.reset();
    lexicon_.reset();
    LexiconResult<Lexicon> l = Lexicon::open({.path = dir_.file("lex.sqlite"),
                                              .clock = clock(),
                                              .password_hashing = kFastHashing,
                                              .session_seconds = kSessionSeconds});
    ASSERT_TRUE(l.ok()) << l.error();
    lexicon_ = std::make_unique<Lexicon>(std::move(l).value());
    if (accounts) {
      ASSERT_TRUE(lexicon_->createUser("root", "root password", Role::Admin).ok());
      ASSERT_TRUE(lexicon_->createUser("ana", "ana password", Role::Transcriber).ok());
      ASSERT_TRUE(lexicon_->createUser("rita", "rita password", Role::Reviewer).ok());
    }
    server_ = std::make_unique<StudioServer>(
        *lexicon_, StudioSettings{.port = 0, .accounts = accounts, .login_failure_delay_ms = 0});
    Status s = server_->start();
    ASSERT_TRUE(s.ok()) << s.error();
  }

  // 2026-01-01T00:00:00.000Z plus seconds_, which a test moves.
  std::function<std::string()> clock() {
    return [this] {
      const std::int64_t t = seconds_.load();
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "2026-01-%02dT%02d:%02d:%02d.000Z",
                    static_cast<int>(1 + t / 86400), static_cast<int>(t / 3600 % 24),
                    static_cast<int>(t / 60 % 60), static_cast<int>(t % 60));
      return std::string(buffer);
    };
  }

  struct Reply {
    int status = 0;
    json body;
    std::string text;
    std::string set_cookie;
  };
  // A signed-in client: the cookie and the CSRF token it was given.
  struct Client {
    std::string cookie;
    std::string csrf;
  };

  Reply send(const std::string& method, const std::string& path, const json& body = nullptr,
             const Client* as = nullptr, std::optional<std::string> csrf = std::nullopt) const {
    httplib::Client c("127.0.0.1", server_->port());
    c.set_read_timeout(60, 0);
    httplib::Headers headers;
    if (as) headers.emplace("Cookie", as->cookie);
    if (csrf)
      headers.emplace("X-CSRF-Token", *csrf);
    else if (as)
      headers.emplace("X-CSRF-Token", as->csrf);
    const std::string text = body.is_null() ? "" : body.dump();
    httplib::Result r = method == "GET"    ? c.Get(path, headers)
                        : method == "POST" ? c.Post(path, headers, text, "application/json")
                        : method == "PUT"  ? c.Put(path, headers, text, "application/json")
                                           : c.Delete(path, headers);
    Reply out;
    if (!r) {
      ADD_FAILURE() << method << " " << path << ": no response";
      return out;
    }
    out.status = r->status;
    out.text = r->body;
    out.set_cookie = r->get_header_value("Set-Cookie");
    out.body = json::parse(r->body, nullptr, false);
    return out;
  }

  Client signIn(const std::string& name, const std::string& password) const {
    Reply r = send("POST", "/api/login", {{"name", name}, {"password", password}});
    EXPECT_EQ(r.status, 200) << r.text;
    Client c;
    c.cookie = r.set_cookie.substr(0, r.set_cookie.find(';'));
    if (r.body.is_object() && r.body.contains("csrf_token")) c.csrf = r.body["csrf_token"];
    return c;
  }

  static json signBody(const std::string& gloss) {
    return {{"gloss", gloss}, {"transcriber", "someone else"}, {"dominant", json::object()}};
  }

  TempDir dir_;
  std::atomic<std::int64_t> seconds_{0};  // read by the server's threads
  std::unique_ptr<Lexicon> lexicon_;
  std::unique_ptr<StudioServer> server_;
};

TEST_F(StudioAccounts, WithoutASessionOnlyHealthSignInAndMeAreAnswered) {
  EXPECT_EQ(send("GET", "/api/health").status, 200);
  Reply me = send("GET", "/api/me");
  EXPECT_EQ(me.status, 200);
  EXPECT_EQ(me.body["accounts"], true);
  EXPECT_TRUE(me.body["user"].is_null());
  for (const char* path : {"/api/signs", "/api/library", "/api/export", "/api/users"}) {
    Reply r = send("GET", path);
    EXPECT_EQ(r.status, 401) << path;
    EXPECT_NE(r.text.find("sign in"), std::string::npos) << r.text;
  }
  EXPECT_EQ(send("POST", "/api/signs", signBody("HOUSE")).status, 401);
  Client forged{"handshape_session=" + std::string(64, 'a'), "x"};
  EXPECT_EQ(send("GET", "/api/signs", nullptr, &forged).status, 401);
}

TEST_F(StudioAccounts, AWrongPasswordAndAnUnknownNameGetTheSame401) {
  Reply wrong = send("POST", "/api/login", {{"name", "ana"}, {"password", "not hers"}});
  Reply unknown = send("POST", "/api/login", {{"name", "nobody"}, {"password", "ana password"}});
  EXPECT_EQ(wrong.status, 401);
  EXPECT_EQ(unknown.status, 401);
  EXPECT_EQ(wrong.text, unknown.text) << "no hint whether the name exists";
  EXPECT_TRUE(wrong.set_cookie.empty());
}

TEST_F(StudioAccounts, SignInGivesAStrictHttpOnlyCookieAndWritesNeedTheCsrfHeader) {
  Reply r = send("POST", "/api/login", {{"name", "Ana"}, {"password", "ana password"}});
  ASSERT_EQ(r.status, 200) << r.text;
  EXPECT_NE(r.set_cookie.find("HttpOnly"), std::string::npos) << r.set_cookie;
  EXPECT_NE(r.set_cookie.find("SameSite=Strict"), std::string::npos) << r.set_cookie;
  EXPECT_EQ(r.body["user"]["name"], "ana");
  EXPECT_EQ(r.body["user"]["role"], "transcriber");
  const Client ana{r.set_cookie.substr(0, r.set_cookie.find(';')), r.body["csrf_token"]};

  Reply me = send("GET", "/api/me", nullptr, &ana);
  EXPECT_EQ(me.body["user"]["name"], "ana");
  EXPECT_EQ(me.body["csrf_token"], ana.csrf);
  EXPECT_EQ(send("GET", "/api/signs", nullptr, &ana).status, 200);

  Reply missing = send("POST", "/api/signs", signBody("HOUSE"), &ana, "");
  EXPECT_EQ(missing.status, 403);
  EXPECT_NE(missing.text.find("X-CSRF-Token"), std::string::npos) << missing.text;
  EXPECT_EQ(send("POST", "/api/signs", signBody("HOUSE"), &ana, std::string(64, '0')).status, 403);
  EXPECT_EQ(send("POST", "/api/signs", signBody("HOUSE"), &ana).status, 201);
}

TEST_F(StudioAccounts, TheTranscriberOfARevisionIsTheSignedInUser) {
  const Client ana = signIn("ana", "ana password");
  Reply created = send("POST", "/api/signs", signBody("HOUSE"), &ana);
  ASSERT_EQ(created.status, 201) << created.text;
  EXPECT_EQ(created.body["transcriber"], "ana") << "the client's transcriber is ignored";
  const std::string sign = "/api/signs/" + std::to_string(created.body["sign"].get<int>());
  const Client rita = signIn("rita", "rita password");
  Reply revised = send("PUT", sign, signBody("HOME"), &rita);
  ASSERT_EQ(revised.status, 200) << revised.text;
  EXPECT_EQ(revised.body["transcriber"], "rita");
  Reply deleted = send("DELETE", sign + "?transcriber=mallory", nullptr, &ana);
  ASSERT_EQ(deleted.status, 200) << deleted.text;
  EXPECT_EQ(deleted.body["transcriber"], "ana");
  Reply restored = send("POST", sign + "/revisions/1/restore", nullptr, &rita);
  ASSERT_EQ(restored.status, 201) << restored.text;
  EXPECT_EQ(restored.body["transcriber"], "rita");
}

TEST_F(StudioAccounts, ReviewersReviewTranscribersCannotAndTheHistoryShowsWhoDidWhat) {
  const Client ana = signIn("ana", "ana password");
  Reply created = send("POST", "/api/signs", signBody("HOUSE"), &ana);
  ASSERT_EQ(created.status, 201) << created.text;
  const std::string sign = "/api/signs/" + std::to_string(created.body["sign"].get<int>());

  Reply by_transcriber =
      send("POST", sign + "/revisions/1/review", {{"verdict", "approved"}}, &ana);
  EXPECT_EQ(by_transcriber.status, 403) << by_transcriber.text;
  const Client rita = signIn("rita", "rita password");
  EXPECT_EQ(send("POST", sign + "/revisions/1/review", {{"verdict", "maybe"}}, &rita).status, 400);
  EXPECT_EQ(send("POST", sign + "/revisions/9/review", {{"verdict", "approved"}}, &rita).status,
            404);
  Reply review =
      send("POST", sign + "/revisions/1/review",
           {{"verdict", "changes_requested"}, {"comment", "bend the index more"}}, &rita);
  ASSERT_EQ(review.status, 201) << review.text;
  EXPECT_EQ(review.body["reviewer"], "rita");

  Reply history = send("GET", sign + "/revisions", nullptr, &ana);
  ASSERT_EQ(history.status, 200) << history.text;
  const json& first = history.body["revisions"][0];
  EXPECT_EQ(first["transcriber"], "ana");
  ASSERT_EQ(first["reviews"].size(), 1u);
  EXPECT_EQ(first["reviews"][0]["reviewer"], "rita");
  EXPECT_EQ(first["reviews"][0]["verdict"], "changes_requested");
  EXPECT_EQ(first["reviews"][0]["comment"], "bend the index more");
}

TEST_F(StudioAccounts, OnlyAnAdminManagesUsersAndImports) {
  const Client rita = signIn("rita", "rita password");
  EXPECT_EQ(send("GET", "/api/users", nullptr, &rita).status, 403);
  EXPECT_EQ(send("POST", "/api/users",
                 {{"name", "bo"}, {"password", "bo password"}, {"role", "admin"}}, &rita)
                .status,
            403);
  Reply import = send("POST", "/api/import", json::object({{"signs", json::array()}}), &rita);
  EXPECT_EQ(import.status, 403) << import.text;

  const Client root = signIn("root", "root password");
  Reply added = send("POST", "/api/users",
                     {{"name", "bo"}, {"password", "bo password"}, {"role", "transcriber"}}, &root);
  ASSERT_EQ(added.status, 201) << added.text;
  Reply promoted = send("PUT", "/api/users/bo", {{"role", "reviewer"}}, &root);
  ASSERT_EQ(promoted.status, 200) << promoted.text;
  EXPECT_EQ(promoted.body["role"], "reviewer");
  Reply listed = send("GET", "/api/users", nullptr, &root);
  ASSERT_EQ(listed.status, 200);
  EXPECT_EQ(listed.body["users"].size(), 4u);
  EXPECT_EQ(listed.text.find("argon2"), std::string::npos) << "hashes never leave the lexicon";
  // A role change applies to a session already open.
  EXPECT_EQ(send("PUT", "/api/users/rita", {{"role", "transcriber"}}, &root).status, 200);
  EXPECT_EQ(send("POST", "/api/signs", signBody("X"), &rita).status, 201);
  Reply demoted_review =
      send("POST", "/api/signs/1/revisions/1/review", {{"verdict", "approved"}}, &rita);
  EXPECT_EQ(demoted_review.status, 403) << demoted_review.text;
  // Disabling a user ends its sessions.
  EXPECT_EQ(send("PUT", "/api/users/rita", {{"disabled", true}}, &root).status, 200);
  EXPECT_EQ(send("GET", "/api/signs", nullptr, &rita).status, 401);
}

TEST_F(StudioAccounts, ASessionEndsWhenItExpiresOrOnSignOut) {
  const Client ana = signIn("ana", "ana password");
  seconds_ = kSessionSeconds - 1;
  EXPECT_EQ(send("GET", "/api/signs", nullptr, &ana).status, 200);
  seconds_ = kSessionSeconds;
  EXPECT_EQ(send("GET", "/api/signs", nullptr, &ana).status, 401);

  const Client again = signIn("ana", "ana password");
  EXPECT_EQ(send("GET", "/api/signs", nullptr, &again).status, 200);
  Reply out = send("POST", "/api/logout", nullptr, &again);
  EXPECT_EQ(out.status, 200) << out.text;
  EXPECT_NE(out.set_cookie.find("Max-Age=0"), std::string::npos) << out.set_cookie;
  EXPECT_EQ(send("GET", "/api/signs", nullptr, &again).status, 401);
}

TEST_F(StudioAccounts, TheSingleUserLocalModeHasNoSignIn) {
  start(false);
  Reply me = send("GET", "/api/me");
  EXPECT_EQ(me.status, 200);
  EXPECT_EQ(me.body["accounts"], false);
  EXPECT_EQ(send("POST", "/api/login", {{"name", "ana"}, {"password", "ana password"}}).status,
            404);
  Reply created = send("POST", "/api/signs", signBody("HOUSE"));
  ASSERT_EQ(created.status, 201) << created.text;
  EXPECT_EQ(created.body["transcriber"], "someone else") << "the client's transcriber is kept";
}

}  // namespace
}  // namespace handshape
