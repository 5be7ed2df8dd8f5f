// Two studios on one PostgreSQL lexicon, over HTTP: what one saves the other
// serves, and "save on top of revision N" is the same 409 across studios as
// within one, with exactly one winner when many save on top of one revision;
// and the accounts are shared as the signs are.
#include "handshape/studio/studio_server.h"

#include <gtest/gtest.h>

#include "lexicon/lexicon_backends.h"
#include <atomic>
#include <httplib.h>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace handshape {
namespace {

using nlohmann::json;
using testing::TestBackend;
using testing::TestStorage;

struct Studio {
  std::unique_ptr<Lexicon> lexicon;
  std::unique_ptr<StudioServer> server;
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", server->port());
    c.set_read_timeout(60, 0);
    return c;
  }
};

Studio startStudio(const std::string& db, bool accounts = false) {
  Studio s;
  // libsodium's minimum Argon2id cost (OPSLIMIT_MIN, MEMLIMIT_MIN): quick sign-ins.
  LexiconResult<Lexicon> l =
      Lexicon::open({.path = db, .pool_size = 4, .password_hashing = {1, 8192}});
  if (!l) throw std::runtime_error(l.error());
  s.lexicon = std::make_unique<Lexicon>(std::move(l).value());
  s.server = std::make_unique<StudioServer>(
      *s.lexicon, StudioSettings{.port = 0, .accounts = accounts, .login_failure_delay_ms = 0});
  if (Status st = s.server->start(); !st) throw std::runtime_error(st.error());
  return s;
}

std::string signBody(const std::string& gloss, std::optional<int> base = std::nullopt) {
  json body = {{"gloss", gloss}, {"dominant", {{"format", "handshape/1"}}}};
  if (base) body["base_revision"] = *base;
  return body.dump();
}

TEST(StudioPostgres, TwoStudiosShareOneLexiconAndConflictAsOne) {
  TestStorage storage(TestBackend::Postgres);
  const std::string db = storage.fresh();
  Studio a = startStudio(db), b = startStudio(db);
  httplib::Result created = a.client().Post("/api/signs", signBody("MOTHER"), "application/json");
  ASSERT_TRUE(created);
  ASSERT_EQ(created->status, 201) << created->body;
  const std::string path =
      "/api/signs/" + std::to_string(json::parse(created->body)["sign"].get<int>());
  httplib::Result seen = b.client().Get(path);
  ASSERT_TRUE(seen);
  EXPECT_EQ(json::parse(seen->body)["gloss"], "MOTHER");
  httplib::Result health = b.client().Get("/api/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(json::parse(health->body)["schema_version"], Lexicon::schemaVersion());

  httplib::Result saved = b.client().Put(path, signBody("MOM", 1), "application/json");
  ASSERT_TRUE(saved);
  EXPECT_EQ(saved->status, 200) << saved->body;
  httplib::Result stale = a.client().Put(path, signBody("MA", 1), "application/json");
  ASSERT_TRUE(stale);
  EXPECT_EQ(stale->status, 409) << stale->body;
  EXPECT_NE(stale->body.find("current one is 2"), std::string::npos) << stale->body;

  // Eight editors, four per studio, all on revision 2: one 200, seven 409.
  std::atomic<int> ok{0}, conflict{0}, other{0};
  std::vector<std::thread> editors;
  for (int i = 0; i < 8; ++i)
    editors.emplace_back([&, i] {
      const Studio& s = i % 2 == 0 ? a : b;
      httplib::Result r =
          s.client().Put(path, signBody("EDIT " + std::to_string(i), 2), "application/json");
      if (r && r->status == 200)
        ++ok;
      else if (r && r->status == 409)
        ++conflict;
      else
        ++other;
    });
  for (std::thread& t : editors) t.join();
  EXPECT_EQ(ok.load(), 1);
  EXPECT_EQ(conflict.load(), 7);
  EXPECT_EQ(other.load(), 0);
  httplib::Result history = a.client().Get(path + "/revisions");
  ASSERT_TRUE(history);
  EXPECT_EQ(json::parse(history->body)["revisions"].size(), 3u);
  a.server->stop();
  b.server->stop();
}

// The accounts live in the shared database: a user added through one studio
// signs in on the other, a session from one is valid on the other, and a
// review written through one is in the other's history.
TEST(StudioPostgres, TwoStudiosShareUsersSessionsAndReviews) {
  TestStorage storage(TestBackend::Postgres);
  const std::string db = storage.fresh();
  Studio a = startStudio(db, true), b = startStudio(db, true);
  ASSERT_TRUE(a.lexicon->createUser("root", "root password", Role::Admin).ok());
  auto signIn = [](const Studio& s, const std::string& name, const std::string& password) {
    httplib::Result r = s.client().Post(
        "/api/login", json{{"name", name}, {"password", password}}.dump(), "application/json");
    EXPECT_TRUE(r && r->status == 200) << (r ? r->body : "no response");
    const std::string cookie = r ? r->get_header_value("Set-Cookie") : "";
    return httplib::Headers{
        {"Cookie", cookie.substr(0, cookie.find(';'))},
        {"X-CSRF-Token", r ? json::parse(r->body)["csrf_token"].get<std::string>() : ""}};
  };
  const httplib::Headers root = signIn(b, "root", "root password");
  httplib::Result added = b.client().Post(
      "/api/users", root,
      json{{"name", "rita"}, {"password", "rita password"}, {"role", "reviewer"}}.dump(),
      "application/json");
  ASSERT_TRUE(added);
  ASSERT_EQ(added->status, 201) << added->body;
  const httplib::Headers rita = signIn(a, "rita", "rita password");
  httplib::Result created =
      b.client().Post("/api/signs", rita, signBody("MOTHER"), "application/json");
  ASSERT_TRUE(created);
  ASSERT_EQ(created->status, 201) << created->body;
  EXPECT_EQ(json::parse(created->body)["transcriber"], "rita");
  const std::string path =
      "/api/signs/" + std::to_string(json::parse(created->body)["sign"].get<int>());
  httplib::Result review = a.client().Post(
      path + "/revisions/1/review", rita, json{{"verdict", "approved"}}.dump(), "application/json");
  ASSERT_TRUE(review);
  ASSERT_EQ(review->status, 201) << review->body;
  httplib::Result history = b.client().Get(path + "/revisions", root);
  ASSERT_TRUE(history);
  const json reviews = json::parse(history->body)["revisions"][0]["reviews"];
  ASSERT_EQ(reviews.size(), 1u) << history->body;
  EXPECT_EQ(reviews[0]["reviewer"], "rita");
  EXPECT_EQ(reviews[0]["verdict"], "approved");
  a.server->stop();
  b.server->stop();
}

}  // namespace
}  // namespace handshape
