// The studio's JSON API, end to end over HTTP: every endpoint, and every
// error (malformed and oversized requests, unknown routes, wrong methods,
// foreign Host headers, busy and broken databases), with many clients at once.
#include "handshape/studio/studio_server.h"

#include "handshape/formats/pose_json.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/lexicon/lexicon_exchange.h"
#include "handshape/model/hand_model.h"
#include "handshape/studio/web_assets.h"

#include <gtest/gtest.h>

#include "support/temp_dir.h"
#include "support/tolerances.h"
#include <arpa/inet.h>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <httplib.h>
#include <netinet/in.h>
#include <optional>
#include <poll.h>
#include <sqlite3.h>
#include <sstream>
#include <string>
#include <sys/socket.h>
#include <thread>
#include <tuple>
#include <unistd.h>
#include <vector>

namespace handshape {
namespace {

using nlohmann::json;
using testing::TempDir;

HandshapeControls fist() {
  HandshapeControls c;
  for (Finger f : kFingers) {
    c.finger(f).bend = 90;
    c.finger(f).hook = 100;
  }
  return c;
}

std::vector<LibraryShape> testLibrary() {
  LibraryShape b;
  b.id = "b";
  b.name = "B";
  b.description = "flat hand";
  b.group = "alphabet";
  b.names = {{"letter", "B"}, {"slpaa", "B1"}};
  LibraryShape s;
  s.id = "s";
  s.name = "S";
  s.description = "fist";
  s.shape = {"S", Side::Right, fist()};
  s.group = "alphabet";
  s.names = {{"letter", "S"}};
  return {b, s};
}

class StudioApi : public ::testing::Test {
 protected:
  void SetUp() override { startServer({}); }

  void startServer(StudioHooks hooks, StudioSettings settings = {}) {
    server_.reset();
    lexicon_.reset();
    LexiconResult<Lexicon> l =
        Lexicon::open({.path = dir_.file("lex.sqlite"), .busy_timeout_ms = 100});
    ASSERT_TRUE(l.ok()) << l.error();
    lexicon_ = std::make_unique<Lexicon>(std::move(l).value());
    if (hooks.library.empty()) hooks.library = testLibrary();
    settings.port = 0;
    server_ = std::make_unique<StudioServer>(*lexicon_, settings, std::move(hooks));
    Status s = server_->start();
    ASSERT_TRUE(s.ok()) << s.error();
  }

  // A client that waits as long as a loaded machine needs (httplib's default
  // read timeout is 5 s; 16 writers queue behind one lexicon).
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", server_->port());
    c.set_read_timeout(60, 0);
    c.set_write_timeout(60, 0);
    return c;
  }

  // A request; returns status and parsed body (null if not JSON).
  struct Reply {
    int status = 0;
    json body;
    std::string text;
    std::string content_type;
    httplib::Headers headers;
  };
  Reply send(const std::string& method, const std::string& path, const std::string& body = "",
             const std::string& type = "application/json") const {
    httplib::Client c = client();
    httplib::Result r = method == "GET"      ? c.Get(path)
                        : method == "POST"   ? c.Post(path, body, type)
                        : method == "PUT"    ? c.Put(path, body, type)
                        : method == "DELETE" ? c.Delete(path)
                        : method == "PATCH"  ? c.Patch(path, body, type)
                                             : c.Options(path);
    Reply out;
    if (!r) {
      ADD_FAILURE() << method << " " << path << ": no response";
      return out;
    }
    out.status = r->status;
    out.text = r->body;
    out.content_type = r->get_header_value("Content-Type");
    out.headers = r->headers;
    out.body = json::parse(r->body, nullptr, false);
    return out;
  }
  Reply post(const std::string& path, const json& body) const {
    return send("POST", path, body.dump());
  }

  static json signBody(const std::string& gloss, double index_bend = 0) {
    Handshape h;
    h.controls.finger(Finger::Index).bend = index_bend;
    return {{"gloss", gloss}, {"transcriber", "tester"}, {"dominant", toJson(h)}};
  }

  // Every error reply is JSON with a message.
  static void expectError(const Reply& r, int status, const std::string& fragment = "") {
    EXPECT_EQ(r.status, status) << r.text;
    ASSERT_TRUE(r.body.is_object()) << "not JSON: " << r.text;
    ASSERT_TRUE(r.body.contains("error")) << r.text;
    EXPECT_NE(r.body["error"].get<std::string>().find(fragment), std::string::npos) << r.text;
  }

  TempDir dir_;
  std::unique_ptr<Lexicon> lexicon_;
  std::unique_ptr<StudioServer> server_;
};

TEST_F(StudioApi, HealthAndModel) {
  Reply h = send("GET", "/api/health");
  ASSERT_EQ(h.status, 200);
  EXPECT_EQ(h.body["schema_version"], Lexicon::schemaVersion());
  EXPECT_EQ(h.body["library"], 2);
  Reply m = send("GET", "/api/model");
  ASSERT_EQ(m.status, 200);
  ASSERT_EQ(m.body["controls"].size(), static_cast<std::size_t>(kControlCount));
  for (int i = 0; i < kControlCount; ++i) {
    const auto c = static_cast<Control>(i);
    const RangeDeg r = controlRange(HandModel::standard().limits(), c);
    EXPECT_EQ(m.body["controls"][static_cast<std::size_t>(i)]["name"], name(c));
    EXPECT_EQ(m.body["controls"][static_cast<std::size_t>(i)]["min"], r.min);
    EXPECT_EQ(m.body["controls"][static_cast<std::size_t>(i)]["max"], r.max);
  }
}

TEST_F(StudioApi, PoseMatchesTheLibraryAndReportsClampsAndTheNearestLibraryShape) {
  Handshape h;
  h.side = Side::Left;
  h.controls = fist();
  h.controls.finger(Finger::Index).bend = 500;  // out of range
  Reply r = post("/api/pose", toJson(h));
  ASSERT_EQ(r.status, 200) << r.text;
  HandPose pose;
  ClampReport clamps;
  poseFromControls(HandModel::standard(), h.controls, pose, &clamps, {.side = Side::Left});
  for (int i = 0; i < kLandmarkCount; ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(r.body["landmarks"][static_cast<std::size_t>(i)][static_cast<std::size_t>(k)]
                      .get<double>(),
                  pose.landmarks[static_cast<std::size_t>(i)][k], testing::kPositionCrossCheckMm);
  ASSERT_EQ(r.body["clamped"].size(), 1u);
  EXPECT_EQ(r.body["clamped"][0]["control"], "index.bend");
  EXPECT_EQ(r.body["clamped"][0]["asked"], 500);
  EXPECT_EQ(r.body["nearest_library"][0]["id"], "s") << "a fist is nearest to S";
  EXPECT_EQ(r.body["nearest_library"][1]["id"], "b");
  EXPECT_LT(r.body["nearest_library"][0]["distance_mm"].get<double>(),
            r.body["nearest_library"][1]["distance_mm"].get<double>());
  EXPECT_TRUE(r.body["collisions"].is_null()) << "no collision checker plugged in";

  expectError(post("/api/pose", {{"index", {{"bend", "x"}}}}), 400,
              "index.bend: expected a number");
  expectError(post("/api/pose", {{"indx", {}}}), 400, "indx: unknown field");
}

TEST_F(StudioApi, HooksArePluggedThrough) {
  StudioHooks hooks;
  hooks.collisions = [](const HandshapeControls& c) {
    return json::array({{{"a", "index.distal"}, {"b", "middle.distal"}, {"depth_mm", c.thumb.ip}}});
  };
  hooks.thumbnail = [](const LibraryShape& e) -> std::optional<std::string> {
    if (e.id != "b") return std::nullopt;
    return std::string("\x89PNG fake", 9);
  };
  startServer(std::move(hooks));
  Handshape h;
  h.controls.thumb.ip = 3;
  Reply r = post("/api/pose", toJson(h));
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.body["collisions"][0]["depth_mm"], 3);
  Reply lib = send("GET", "/api/library");
  ASSERT_EQ(lib.status, 200);
  EXPECT_EQ(lib.body["entries"][0]["thumbnail"], "/api/library/b/thumbnail.png");
  Reply png = send("GET", "/api/library/b/thumbnail.png");
  EXPECT_EQ(png.status, 200);
  EXPECT_EQ(png.content_type, "image/png");
  EXPECT_EQ(png.text.size(), 9u);
  expectError(send("GET", "/api/library/s/thumbnail.png"), 404, "no thumbnail");
  expectError(send("GET", "/api/library/zz/thumbnail.png"), 404, "no library handshape");
}

TEST_F(StudioApi, TheHandMeshIsServedPerSide) {
  StudioHooks hooks;
  std::vector<Side> asked;
  hooks.hand_glb = [&asked](Side side) -> Result<std::string> {
    asked.push_back(side);
    if (side == Side::Left) return Error{"no left mesh today"};
    return std::string("glTF\x02\0\0\0", 8);
  };
  startServer(std::move(hooks));
  EXPECT_EQ(send("GET", "/api/health").body["hand_mesh"], true);
  Reply glb = send("GET", "/api/hand.glb");
  EXPECT_EQ(glb.status, 200);
  EXPECT_EQ(glb.content_type, "model/gltf-binary");
  EXPECT_EQ(glb.text.substr(0, 4), "glTF");
  expectError(send("GET", "/api/hand.glb?hand=left"), 500, "no left mesh today");
  expectError(send("GET", "/api/hand.glb?hand=up"), 400, "hand must be 'right' or 'left'");
  EXPECT_EQ(asked, (std::vector<Side>{Side::Right, Side::Left}));
}

TEST_F(StudioApi, WithoutAHandMeshTheGlbIsNotFound) {
  EXPECT_EQ(send("GET", "/api/health").body["hand_mesh"], false);
  expectError(send("GET", "/api/hand.glb"), 404, "no hand mesh");
}

TEST_F(StudioApi, SpellRequestsAreCheckedThenHandedToTheHook) {
  expectError(post("/api/spell", {{"text", "ab"}}), 404, "cannot fingerspell");
  StudioHooks hooks;
  std::vector<SpellRequest> asked;
  hooks.spell = [&asked](const SpellRequest& r) -> Result<json> {
    asked.push_back(r);
    if (r.text.find('#') != std::string::npos) return Error{"unknown character '#'"};
    return json{{"fps", 60}, {"frames", json::array()}};
  };
  startServer(std::move(hooks));
  Reply ok = post("/api/spell", {{"text", "hello"}, {"letters_per_second", 2.5}, {"hand", "left"}});
  EXPECT_EQ(ok.status, 200) << ok.text;
  EXPECT_EQ(ok.body["fps"], 60);
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_EQ(asked[0].text, "hello");
  EXPECT_EQ(asked[0].letters_per_second, 2.5);
  EXPECT_EQ(asked[0].side, Side::Left);
  // Defaults: 4 letters/s, the right hand.
  EXPECT_EQ(post("/api/spell", {{"text", "b"}}).status, 200);
  ASSERT_EQ(asked.size(), 2u);
  EXPECT_EQ(asked[1].letters_per_second, 4.0);
  EXPECT_EQ(asked[1].side, Side::Right);
  // The hook's error is the request's fault; every other bad field is caught first.
  expectError(post("/api/spell", {{"text", "a#b"}}), 400, "unknown character '#'");
  expectError(post("/api/spell", json::object()), 400, "text: missing");
  expectError(post("/api/spell", {{"text", ""}}), 400, "text: empty");
  expectError(post("/api/spell", {{"text", 7}}), 400, "text: expected a string");
  expectError(post("/api/spell", {{"text", std::string(kMaxStudioSpellCharacters + 1, 'a')}}), 400,
              "at most 200");
  expectError(post("/api/spell", {{"text", "a"}, {"letters_per_second", 0}}), 400,
              "letters_per_second");
  expectError(post("/api/spell", {{"text", "a"}, {"letters_per_second", "fast"}}), 400,
              "letters_per_second");
  expectError(post("/api/spell", {{"text", "a"}, {"hand", "up"}}), 400, "hand: must be");
  expectError(post("/api/spell", {{"text", "a"}, {"speed", 3}}), 400, "speed: unknown field");
  EXPECT_EQ(asked.size(), 3u);  // only the three well-formed requests reached the hook
}

TEST_F(StudioApi, LibraryListsEveryEntryWithItsHandshape) {
  Reply lib = send("GET", "/api/library");
  ASSERT_EQ(lib.status, 200);
  ASSERT_EQ(lib.body["entries"].size(), 2u);
  EXPECT_EQ(lib.body["entries"][1]["name"], "S");
  EXPECT_EQ(lib.body["entries"][0]["group"], "alphabet");
  EXPECT_EQ(lib.body["entries"][0]["names"],
            json::parse(
                R"([{"inventory": "letter", "name": "B"}, {"inventory": "slpaa", "name": "B1"}])"));
  Result<Handshape> s = handshapeFromJson(lib.body["entries"][1]["handshape"]);
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_EQ(s.value().controls, fist());
  EXPECT_TRUE(lib.body["entries"][0]["thumbnail"].is_null());
  expectError(send("GET", "/api/library/b/thumbnail.png"), 404);
}

TEST_F(StudioApi, SignsLifeCycle) {
  Reply created = post("/api/signs", signBody("MOTHER", 10));
  ASSERT_EQ(created.status, 201) << created.text;
  const int id = created.body["sign"];
  EXPECT_EQ(created.body["revision"], 1);
  bool has_location = false;
  for (const auto& [k, v] : created.headers)
    has_location = has_location || (k == "Location" && v == "/api/signs/" + std::to_string(id));
  EXPECT_TRUE(has_location);
  const std::string path = "/api/signs/" + std::to_string(id);

  json edit = signBody("MOTHER", 20);
  edit["base_revision"] = 1;
  Reply revised = send("PUT", path, edit.dump());
  ASSERT_EQ(revised.status, 200) << revised.text;
  EXPECT_EQ(revised.body["revision"], 2);
  // A second editor still on revision 1 gets a conflict, and nothing changes.
  expectError(send("PUT", path, edit.dump()), 409, "current one is 2");

  Reply current = send("GET", path);
  ASSERT_EQ(current.status, 200);
  EXPECT_EQ(current.body["dominant"]["index"]["bend"], 20);

  Reply history = send("GET", path + "/revisions");
  ASSERT_EQ(history.status, 200);
  ASSERT_EQ(history.body["revisions"].size(), 2u);
  EXPECT_EQ(history.body["revisions"][0]["dominant"]["index"]["bend"], 10);
  Reply one = send("GET", path + "/revisions/1");
  ASSERT_EQ(one.status, 200);
  EXPECT_EQ(one.body["revision"], 1);

  Reply restored = post(path + "/revisions/1/restore", {{"transcriber", "reviewer"}});
  ASSERT_EQ(restored.status, 201) << restored.text;
  EXPECT_EQ(restored.body["revision"], 3);
  EXPECT_EQ(restored.body["restored_from"], 1);
  EXPECT_EQ(restored.body["dominant"]["index"]["bend"], 10);
  EXPECT_EQ(restored.body["transcriber"], "reviewer");

  Reply deleted = send("DELETE", path + "?transcriber=editor&base_revision=3");
  ASSERT_EQ(deleted.status, 200) << deleted.text;
  EXPECT_EQ(deleted.body["deleted"], true);
  EXPECT_EQ(send("GET", "/api/signs?q=moth").body["signs"].size(), 0u);
  EXPECT_EQ(send("GET", "/api/signs?q=moth&include_deleted=true").body["signs"].size(), 1u);
  expectError(send("DELETE", path), 409, "already deleted");
  EXPECT_EQ(post(path + "/revisions/3/restore", json::object()).status, 201);

  expectError(send("GET", "/api/signs/999"), 404, "no sign 999");
  expectError(send("GET", "/api/signs/abc"), 404);
  expectError(send("GET", path + "/revisions/9"), 404, "no revision 9");
  expectError(send("PUT", "/api/signs/999", signBody("X").dump()), 404);
  expectError(post("/api/signs/999/revisions/1/restore", json::object()), 404);
  expectError(post(path + "/revisions/1/restore", {{"who", "x"}}), 400, "who: unknown field");
}

TEST_F(StudioApi, SignRequestsAreValidatedFieldByField) {
  expectError(post("/api/signs", {{"dominant", json::object()}}), 400, "gloss: missing");
  expectError(post("/api/signs", {{"gloss", "X"}}), 400, "dominant: missing");
  expectError(post("/api/signs", {{"gloss", 5}, {"dominant", json::object()}}), 400,
              "gloss: expected a string");
  expectError(post("/api/signs", {{"gloss", "X"}, {"dominant", {{"thumb", {{"ip", true}}}}}}), 400,
              "dominant.thumb.ip: expected a number");
  expectError(post("/api/signs", {{"gloss", "X"}, {"dominant", json::object()}, {"colour", 1}}),
              400, "colour: unknown field");
  expectError(post("/api/signs", {{"gloss", "   "}, {"dominant", json::object()}}), 400,
              "gloss: must not be empty");
  expectError(post("/api/signs", json::array()), 400, "expected a JSON object");
  json bad_base = signBody("X");
  bad_base["base_revision"] = "one";
  expectError(send("PUT", "/api/signs/1", bad_base.dump()), 400, "base_revision");
  expectError(send("GET", "/api/signs?limit=0"), 400, "limit");
  expectError(send("GET", "/api/signs?limit=ten"), 400, "limit");
  expectError(send("GET", "/api/signs?include_deleted=maybe"), 400, "include_deleted");
  EXPECT_EQ(lexicon_->signCount().value(), 0);
}

TEST_F(StudioApi, SearchByGlossAndByHandshape) {
  ASSERT_EQ(post("/api/signs", signBody("GRANDMOTHER")).status, 201);
  ASSERT_EQ(post("/api/signs", signBody("MOTHER", 60)).status, 201);
  json fist_sign = signBody("FIST");
  fist_sign["dominant"] = toJson(Handshape{"", Side::Right, fist()});
  ASSERT_EQ(post("/api/signs", fist_sign).status, 201);

  Reply by_gloss = send("GET", "/api/signs?q=Mother");
  ASSERT_EQ(by_gloss.status, 200);
  ASSERT_EQ(by_gloss.body["signs"].size(), 2u);
  EXPECT_EQ(by_gloss.body["signs"][0]["gloss"], "MOTHER") << "prefix matches first";
  EXPECT_EQ(send("GET", "/api/signs?limit=1&offset=1").body["signs"].size(), 1u);

  Reply near = post("/api/search/handshape",
                    {{"handshape", toJson(Handshape{"", Side::Right, fist()})}, {"limit", 2}});
  ASSERT_EQ(near.status, 200) << near.text;
  ASSERT_EQ(near.body["signs"].size(), 2u);
  EXPECT_EQ(near.body["signs"][0]["gloss"], "FIST");
  EXPECT_EQ(near.body["signs"][0]["distance"], 0.0);
  EXPECT_EQ(near.body["signs"][1]["gloss"], "MOTHER");
  expectError(post("/api/search/handshape", json::object()), 400, "handshape: missing");
  expectError(post("/api/search/handshape", {{"handshape", json::object()}, {"limit", -1}}), 400,
              "limit");
}

// GET /api/signs with notation features (docs/notation.md, "In the lexicon").
TEST_F(StudioApi, SearchByNotationFeature) {
  ASSERT_EQ(post("/api/signs", signBody("FLAT")).status, 201);
  json fist_sign = signBody("FIST");
  fist_sign["dominant"] = toJson(Handshape{"", Side::Right, fist()});
  ASSERT_EQ(post("/api/signs", fist_sign).status, 201);
  Reply fists = send("GET", "/api/signs?base_form=fist");
  ASSERT_EQ(fists.status, 200) << fists.text;
  ASSERT_EQ(fists.body["signs"].size(), 1u);
  EXPECT_EQ(fists.body["signs"][0]["gloss"], "FIST");
  EXPECT_EQ(fists.body["signs"][0]["notation"]["base_form"], "fist");
  Reply flat = send("GET", "/api/signs?base_form=flathand&spread=false");
  ASSERT_EQ(flat.status, 200) << flat.text;
  ASSERT_EQ(flat.body["signs"].size(), 1u);
  EXPECT_EQ(flat.body["signs"][0]["gloss"], "FLAT");
  EXPECT_EQ(send("GET", "/api/signs?base_form=flathand&spread=true").body["signs"].size(), 0u);
  expectError(send("GET", "/api/signs?base_form=fistt"), 400, "base_form: unknown value");
  expectError(send("GET", "/api/signs?spread=maybe"), 400, "spread");
  expectError(send("GET", "/api/signs?base_form=fist&q=F"), 400, "cannot be combined");
}

TEST_F(StudioApi, TheHamNoSysFontIsServedWhenInstalled) {
  StudioSettings settings;
  settings.hamnosys_font = dir_.file("missing.ttf");
  startServer({}, settings);
  expectError(send("GET", "/api/notation/font"), 404, "HamNoSys font");
  EXPECT_EQ(send("GET", "/api/health").body["hamnosys_font"], false);
  settings.hamnosys_font = dir_.file("font.ttf");
  std::ofstream(settings.hamnosys_font, std::ios::binary) << "not really a font";
  startServer({}, settings);
  EXPECT_EQ(send("GET", "/api/health").body["hamnosys_font"], true);
  Reply font = send("GET", "/api/notation/font");
  EXPECT_EQ(font.status, 200);
  EXPECT_EQ(font.text, "not really a font");
  EXPECT_EQ(font.content_type, "font/ttf");
}

TEST_F(StudioApi, ExportAndImportRoundTripAndBadImportsChangeNothing) {
  ASSERT_EQ(post("/api/signs", signBody("HELLO, \"WORLD\"")).status, 201);
  ASSERT_EQ(send("PUT", "/api/signs/1", signBody("HELLO", 30).dump()).status, 200);
  Reply j = send("GET", "/api/export?format=json");
  ASSERT_EQ(j.status, 200);
  EXPECT_EQ(j.body["format"], kLexiconFormat);
  Reply csv = send("GET", "/api/export?format=csv");
  ASSERT_EQ(csv.status, 200);
  EXPECT_EQ(csv.content_type, "text/csv; charset=utf-8");
  expectError(send("GET", "/api/export?format=xml"), 400, "format");

  // The lexicon already holds these signs: importing its own export again
  // is refused with the duplicates named, unless asked for.
  for (const auto& [format, text, type] :
       {std::tuple{"csv", csv.text, "text/csv"}, std::tuple{"json", j.text, "application/json"}}) {
    Reply twice = send("POST", std::string("/api/import?format=") + format, text, type);
    expectError(twice, 409, "already in the lexicon");
    ASSERT_EQ(twice.body["problems"].size(), 1u) << twice.text;
    EXPECT_NE(twice.body["problems"][0].get<std::string>().find("as sign 1"), std::string::npos);
    EXPECT_EQ(lexicon_->signCount().value(), 1);
  }
  Reply imported =
      send("POST", "/api/import?format=csv&allow_duplicates=true", csv.text, "text/csv");
  ASSERT_EQ(imported.status, 200) << imported.text;
  EXPECT_EQ(imported.body["imported_signs"], 1);
  EXPECT_EQ(imported.body["imported_revisions"], 2);
  Reply imported_json = send("POST", "/api/import?format=json&allow_duplicates=true", j.text);
  ASSERT_EQ(imported_json.status, 200) << imported_json.text;
  Reply all = send("GET", "/api/signs?q=hello");
  ASSERT_EQ(all.body["signs"].size(), 3u);
  for (const json& s : all.body["signs"]) {
    EXPECT_EQ(s["revision"], 2);
    EXPECT_EQ(s["dominant"]["index"]["bend"], 30);
  }

  std::string broken = csv.text;
  broken +=
      "7,1,2026-01-01T00:00:00.000Z,t,BAD,,0,,right,,10,0,0,0,zero,0,0,0,0,0,0,0,0,0,0,0,,,,,,,,,,,"
      ",,,,"
      ",,,,,,,,,,,,,,,,,,,,,\r\n";
  Reply bad = send("POST", "/api/import?format=csv&allow_duplicates=true", broken, "text/csv");
  expectError(bad, 400, "nothing was imported");
  ASSERT_TRUE(bad.body["problems"].is_array());
  ASSERT_EQ(bad.body["problems"].size(), 1u) << bad.text;
  EXPECT_NE(bad.body["problems"][0].get<std::string>().find("line 4"), std::string::npos)
      << bad.text;
  EXPECT_EQ(lexicon_->signCount().value(), 3) << "the good rows before it were not imported either";
  expectError(send("POST", "/api/import?format=json", "{\"format\": 1}"), 400, "format");
  expectError(send("POST", "/api/import?format=yaml", "x"), 400, "format");
  expectError(send("POST", "/api/import", ""), 400);
}

TEST_F(StudioApi, MalformedOversizedUnknownAndWrongMethodRequestsGetJsonErrors) {
  expectError(send("POST", "/api/signs", "{\"gloss\": "), 400, "malformed JSON");
  expectError(send("POST", "/api/pose", "not json at all"), 400, "malformed JSON");
  expectError(send("POST", "/api/pose", ""), 400, "expected a JSON body");
  const std::string big(300 * 1024, ' ');
  expectError(send("POST", "/api/signs", "{" + big + "}"), 413, "at most");
  expectError(send("GET", "/api/nothing-here"), 404, "no such endpoint");
  expectError(send("GET", "/no/such/page.js"), 404);
  Reply wrong = send("DELETE", "/api/library");
  expectError(wrong, 405, "allowed: GET");
  bool allow = false;
  for (const auto& [k, v] : wrong.headers) allow = allow || (k == "Allow" && v == "GET");
  EXPECT_TRUE(allow);
  expectError(send("PATCH", "/api/signs/1", "{}"), 405, "allowed: GET, PUT, DELETE");
  expectError(send("GET", "/api/pose"), 405, "allowed: POST");
}

// Sends raw bytes and returns the whole reply, for requests no client library
// would send.
std::string rawExchange(int port, const std::string& request) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string reply;
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) {
    (void)!write(fd, request.data(), request.size());
    // The server closes the connection after an error reply; a timeout
    // bounds the read if it did not.
    timeval timeout{2, 0};
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    char buffer[4096];
    // Read until the headers and Content-Length bytes of body have arrived.
    for (ssize_t n; (n = read(fd, buffer, sizeof buffer)) > 0;) {
      reply.append(buffer, static_cast<std::size_t>(n));
      const auto end = reply.find("\r\n\r\n");
      const auto length = reply.find("Content-Length: ");
      if (end == std::string::npos || length == std::string::npos) continue;
      if (reply.size() >= end + 4 + std::stoul(reply.substr(length + 16))) break;
    }
  }
  close(fd);
  return reply;
}

TEST_F(StudioApi, GarbledRequestsAndHugeUrisGetJsonErrors) {
  const std::string garbled = rawExchange(server_->port(), "NOT HTTP AT ALL\r\n\r\n");
  EXPECT_TRUE(garbled.starts_with("HTTP/1.1 400")) << garbled;
  EXPECT_NE(garbled.find("{\"error\""), std::string::npos) << garbled;
  const std::string long_uri =
      rawExchange(server_->port(), "GET /api/signs?q=" + std::string(20000, 'a') +
                                       " HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n");
  EXPECT_TRUE(long_uri.starts_with("HTTP/1.1 414")) << long_uri.substr(0, 200);
  EXPECT_NE(long_uri.find("{\"error\""), std::string::npos);
}

TEST_F(StudioApi, BodiesOverTheGlobalCapAreRefusedBeforeTheHandler) {
  StudioSettings small;
  small.max_body_bytes = 1024;
  startServer({}, small);
  const std::string big(4096, 'x');
  Reply r = send("POST", "/api/import?format=csv", big, "text/csv");
  expectError(r, 413);
  EXPECT_EQ(lexicon_->signCount().value(), 0);
}

TEST_F(StudioApi, OnlyRequestsAddressedToLocalhostAreAnswered) {
  httplib::Client c = client();
  httplib::Result r = c.Get("/api/health", {{"Host", "attacker.example:8080"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_NE(r->body.find("localhost"), std::string::npos);
  httplib::Result ok = c.Get("/api/health", {{"Host", "localhost:1234"}});
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
}

TEST_F(StudioApi, ServesThePageAndRefusesPathsOutsideTheWebRoot) {
  Reply index = send("GET", "/");
  EXPECT_TRUE(index.status == 200 || index.status == 503) << index.status;
  EXPECT_EQ(index.content_type, "text/html; charset=utf-8");
  // Scripts go out uncompressed even to a browser that accepts brotli
  // (cpp-httplib's brotli takes seconds on three.js; web_mime.cpp).
  for (const auto& asset : embeddedWebAssets()) {
    if (!asset.path.ends_with(".js")) continue;
    httplib::Client c = client();
    httplib::Result js = c.Get(std::string(asset.path), {{"Accept-Encoding", "br, gzip"}});
    ASSERT_TRUE(js);
    EXPECT_EQ(js->status, 200);
    EXPECT_EQ(js->get_header_value("Content-Type"), "application/javascript; charset=utf-8");
    EXPECT_FALSE(js->has_header("Content-Encoding")) << asset.path;
    EXPECT_EQ(js->body.size(), asset.data.size());
  }
  EXPECT_EQ(mimeType("/wasm/handshape_model.wasm"), "application/wasm");

  std::filesystem::create_directories(dir_.path() / "web");
  std::ofstream(dir_.path() / "web" / "index.html") << "<p>dev page</p>";
  std::ofstream(dir_.path() / "secret.txt") << "secret";
  StudioSettings dev;
  dev.web_root = (dir_.path() / "web").string();
  startServer({}, dev);
  Reply page = send("GET", "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.text, "<p>dev page</p>");
  expectError(send("GET", "/../secret.txt"), 404);
  expectError(send("GET", "/%2e%2e/secret.txt"), 404);
}

TEST_F(StudioApi, DatabaseErrorsAre5xxAndLeaveNothingHalfWritten) {
  // Another program holds the write lock longer than the busy timeout.
  sqlite3* other = nullptr;
  sqlite3_open(dir_.file("lex.sqlite").c_str(), &other);
  ASSERT_EQ(sqlite3_exec(other, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
  expectError(post("/api/signs", signBody("WAITING")), 503, "lock");
  EXPECT_EQ(send("GET", "/api/signs").status, 200) << "reads go on beside the writer";
  sqlite3_exec(other, "ROLLBACK", nullptr, nullptr, nullptr);
  EXPECT_EQ(lexicon_->signCount().value(), 0);

  // A row another program broke: 500 naming the row, other signs unaffected.
  ASSERT_EQ(post("/api/signs", signBody("GOOD")).status, 201);
  ASSERT_EQ(sqlite3_exec(other,
                         "INSERT INTO signs (id, created_at) VALUES (2, 'x');"
                         "INSERT INTO revisions (sign_id, number, created_at, gloss, dominant) "
                         "VALUES (2, 1, 'x', 'BROKEN', '{\"thumb\": 7}')",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(other);
  expectError(send("GET", "/api/signs/2"), 500, "column dominant: thumb: expected an object");
  EXPECT_EQ(send("GET", "/api/signs/1").status, 200);
}

TEST_F(StudioApi, ManyClientsAtOnce) {
  // Every request gets its answer, and no write lands twice or not at all.
  // (Before the server raised httplib's listen backlog of 5, about 1 request
  // in 200 here got no answer at all: ABurstOfConnectionsFitsTheAcceptQueue.)
  constexpr int kClients = 16;
  constexpr int kEach = 10;
  std::atomic<int> created{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kClients; ++t)
    threads.emplace_back([&, t] {
      httplib::Client c = client();
      for (int i = 0; i < kEach; ++i) {
        const std::string body = signBody("C" + std::to_string(t) + "-" + std::to_string(i)).dump();
        httplib::Result r = c.Post("/api/signs", body, "application/json");
        if (r && r->status == 201)
          ++created;
        else
          ADD_FAILURE() << "POST /api/signs: "
                        << (r ? std::to_string(r->status) + " " + r->body
                              : httplib::to_string(r.error()));
        httplib::Result list = c.Get("/api/signs?q=c");
        EXPECT_TRUE(list && list->status == 200)
            << "GET /api/signs: "
            << (list ? std::to_string(list->status) : httplib::to_string(list.error()));
      }
    });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(created.load(), kClients * kEach);
  EXPECT_EQ(lexicon_->signCount().value(), kClients * kEach);
}

// The kernel's count of connections dropped because a listening socket's
// accept queue was full (TcpExt ListenOverflows in /proc/net/netstat; the
// whole machine's), or nullopt where there is no such file.
std::optional<long> listenOverflows() {
  std::ifstream in("/proc/net/netstat");
  std::string names, values;
  while (std::getline(in, names) && std::getline(in, values)) {
    if (names.rfind("TcpExt:", 0) != 0) continue;
    std::istringstream n(names), v(values);
    std::string name, value;
    while (n >> name && v >> value)
      if (name == "ListenOverflows") return std::stol(value);
  }
  return std::nullopt;
}

TEST_F(StudioApi, ABurstOfConnectionsFitsTheAcceptQueue) {
  // 64 connections opened at the same moment. Debian's httplib listens with
  // a backlog of 5; the server raises it (studio_server.cpp). Without that
  // the kernel dropped the handshakes that did not fit: the client waits a
  // second for a retransmission, or gets no answer.
  const std::optional<long> before = listenOverflows();
  if (!before) GTEST_SKIP() << "no /proc/net/netstat on this machine";
  constexpr int kConnections = 64;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(server_->port()));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::vector<int> sockets;
  for (int i = 0; i < kConnections; ++i) {
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK, 0);
    ASSERT_GE(fd, 0);
    sockets.push_back(fd);
    const int r = ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
    ASSERT_TRUE(r == 0 || errno == EINPROGRESS) << std::strerror(errno);
  }
  // Every handshake completes (a dropped one would still be waiting).
  std::vector<pollfd> waiting;
  for (int fd : sockets) waiting.push_back({fd, POLLOUT, 0});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  std::size_t connected = 0;
  while (connected < waiting.size() && std::chrono::steady_clock::now() < deadline) {
    ASSERT_GE(::poll(waiting.data(), waiting.size(), 100), 0);
    connected = 0;
    for (const pollfd& p : waiting) connected += (p.revents & POLLOUT) != 0 ? 1 : 0;
  }
  EXPECT_EQ(connected, sockets.size());
  for (int fd : sockets) ::close(fd);
  EXPECT_EQ(listenOverflows().value() - *before, 0) << "connections dropped by a full accept queue";
}

// ---- security (docs/studio.md, "Security") -------------------------------------

std::string get(int port, const std::string& target, const std::string& host = "localhost") {
  return rawExchange(
      port, "GET " + target + " HTTP/1.1\r\nHost: " + host + "\r\nConnection: close\r\n\r\n");
}

TEST_F(StudioApi, TheWebRootServesNothingOutsideItself) {
  std::filesystem::create_directories(dir_.path() / "web");
  std::ofstream(dir_.path() / "web" / "index.html") << "<p>dev page</p>";
  std::ofstream(dir_.path() / "secret.txt") << "top secret";
  std::filesystem::create_symlink(dir_.path() / "secret.txt", dir_.path() / "web" / "link.txt");
  StudioSettings dev;
  dev.web_root = (dir_.path() / "web").string();
  startServer({}, dev);
  const std::string secret = (dir_.path() / "secret.txt").string();
  std::string encoded;
  for (char c : secret) encoded += c == '/' ? std::string("%2F") : std::string(1, c);
  for (const std::string& target : std::vector<std::string>{
           "/" + secret, "/%2F" + encoded.substr(3), "//etc/passwd", "/%2Fetc%2Fpasswd",
           std::string("/link.txt"), std::string("/../secret.txt"), std::string("/.")}) {
    SCOPED_TRACE(target);
    const std::string reply = get(server_->port(), target);
    EXPECT_TRUE(reply.starts_with("HTTP/1.1 404")) << reply.substr(0, 200);
    EXPECT_EQ(reply.find("top secret"), std::string::npos);
    EXPECT_EQ(reply.find("root:"), std::string::npos);
  }
  EXPECT_TRUE(get(server_->port(), "/index.html").starts_with("HTTP/1.1 200"));
}

TEST_F(StudioApi, OnlyExactLoopbackHostNamesAreAnswered) {
  const std::string port = std::to_string(server_->port());
  for (const std::string& host :
       std::vector<std::string>{"127.evil.example:" + port, "127.0.0.1.evil.example",
                                "localhost.evil.example", "127.0.0.2", std::string("evil")}) {
    SCOPED_TRACE(host);
    EXPECT_TRUE(get(server_->port(), "/api/export", host).starts_with("HTTP/1.1 403"));
  }
  for (const std::string& host : std::vector<std::string>{"127.0.0.1:" + port, "localhost:" + port,
                                                          "LocalHost", "[::1]:" + port}) {
    SCOPED_TRACE(host);
    EXPECT_TRUE(get(server_->port(), "/api/health", host).starts_with("HTTP/1.1 200"));
  }
}

TEST_F(StudioApi, WritesFromAnotherOriginOrAsTextPlainAreRefused) {
  const std::string port = std::to_string(server_->port());
  const std::string body = signBody("CROSS").dump();
  httplib::Client c = client();
  auto post = [&](const httplib::Headers& headers, const std::string& type) {
    httplib::Result r = c.Post("/api/signs", headers, body, type.c_str());
    return r ? r->status : 0;
  };
  EXPECT_EQ(post({{"Origin", "http://evil.example"}}, "application/json"), 403);
  EXPECT_EQ(post({{"Origin", "null"}}, "application/json"), 403);
  EXPECT_EQ(post({{"Sec-Fetch-Site", "cross-site"}}, "application/json"), 403);
  // What a <form enctype=text/plain> or a no-cors fetch can send.
  // (httplib refuses a multipart body that is not multipart itself, 400.)
  EXPECT_EQ(post({}, "text/plain"), 415);
  EXPECT_EQ(post({}, "text/plain; charset=utf-8"), 415);
  EXPECT_EQ(post({}, "application/x-www-form-urlencoded"), 415);
  EXPECT_GE(post({}, "multipart/form-data; boundary=x"), 400);
  httplib::Result import =
      c.Post("/api/import?format=json", {{"Origin", "http://evil.example"}},
             json{{"format", kLexiconFormat}, {"signs", json::array()}}.dump(), "application/json");
  ASSERT_TRUE(import);
  EXPECT_EQ(import->status, 403);
  EXPECT_EQ(lexicon_->signCount().value(), 0) << "nothing was written";
  // The studio's own page: same origin.
  EXPECT_EQ(post({{"Origin", "http://127.0.0.1:" + port}, {"Sec-Fetch-Site", "same-origin"}},
                 "application/json"),
            201);
  EXPECT_EQ(lexicon_->signCount().value(), 1);
  httplib::Result del = c.Delete("/api/signs/1", {{"Origin", "http://evil.example"}});
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 403);
  // Reading is not restricted by Origin (the Host check guards it).
  httplib::Result read = c.Get("/api/signs/1", {{"Origin", "http://evil.example"}});
  ASSERT_TRUE(read);
  EXPECT_EQ(read->status, 200);
}

TEST_F(StudioApi, WithATokenTheApiNeedsIt) {
  StudioSettings exposed;
  exposed.api_token = "0123456789abcdef";
  startServer({}, exposed);
  httplib::Client c = client();
  httplib::Result none = c.Get("/api/health");
  ASSERT_TRUE(none);
  EXPECT_EQ(none->status, 401);
  EXPECT_NE(none->body.find("token"), std::string::npos);
  httplib::Result wrong = c.Get("/api/health", {{"Authorization", "Bearer 0123456789abcdeX"}});
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 401);
  httplib::Result bearer = c.Get("/api/health", {{"Authorization", "Bearer 0123456789abcdef"}});
  ASSERT_TRUE(bearer);
  EXPECT_EQ(bearer->status, 200);
  // The page opened with ?token= gets a cookie its own requests carry.
  httplib::Result page = c.Get("/?token=0123456789abcdef");
  ASSERT_TRUE(page);
  const std::string cookie = page->get_header_value("Set-Cookie");
  EXPECT_NE(cookie.find("handshape_studio_token=0123456789abcdef"), std::string::npos) << cookie;
  EXPECT_NE(cookie.find("SameSite=Strict"), std::string::npos);
  EXPECT_NE(cookie.find("HttpOnly"), std::string::npos);
  httplib::Result with_cookie =
      c.Get("/api/health", {{"Cookie", "other=1; handshape_studio_token=0123456789abcdef"}});
  ASSERT_TRUE(with_cookie);
  EXPECT_EQ(with_cookie->status, 200);
  EXPECT_TRUE(c.Get("/?token=wrong")->get_header_value("Set-Cookie").empty());
}

TEST(StudioAddress, LoopbackIsExactlyThisMachine) {
  for (const char* h : {"127.0.0.1", "127.1.2.3", "localhost", "::1", "[::1]"})
    EXPECT_TRUE(isLoopbackAddress(h)) << h;
  for (const char* h : {"0.0.0.0", "::", "", "192.168.1.2", "127.evil.example", "example.com"})
    EXPECT_FALSE(isLoopbackAddress(h)) << h;
}

TEST_F(StudioApi, InvalidUtf8InThePathOrQueryIs400) {
  for (const char* target : {"/api/signs?q=%FF", "/%FF", "/api/signs/%C0%AF", "/api/signs?%FE=1"}) {
    SCOPED_TRACE(target);
    const std::string reply = get(server_->port(), target);
    EXPECT_TRUE(reply.starts_with("HTTP/1.1 400")) << reply.substr(0, 200);
    EXPECT_NE(reply.find("not valid UTF-8"), std::string::npos);
  }
  // In a body: the JSON reader refuses it.
  expectError(send("POST", "/api/signs", "{\"gloss\": \"\xff\", \"dominant\": {}}"), 400, "UTF-8");
}

TEST_F(StudioApi, ImportReportsEveryProblemOfEveryRowTogether) {
  Handshape h;
  json revision = {{"revision", 1},
                   {"created_at", "yesterday"},
                   {"gloss", " "},
                   {"notes", std::string(kMaxNotesBytes + 1, 'n')},
                   {"dominant", toJson(h)}};
  json second = revision;
  second["created_at"] = "2026-12-13T01:06:21.324Z";
  second["gloss"] = "FINE";
  const json file = {
      {"format", kLexiconFormat},
      {"signs", {{{"id", 1}, {"revisions", {revision}}}, {{"id", 2}, {"revisions", {second}}}}}};
  Reply r = send("POST", "/api/import?format=json", file.dump());
  expectError(r, 400, "nothing was imported");
  const std::string problems = r.body["problems"].dump();
  EXPECT_NE(problems.find("signs[0].revisions[0].created_at"), std::string::npos) << problems;
  EXPECT_NE(problems.find("yesterday"), std::string::npos) << problems;
  EXPECT_NE(problems.find("signs[0].revisions[0].gloss: must not be empty"), std::string::npos)
      << problems;
  EXPECT_NE(problems.find("signs[1].revisions[0].notes: longer than"), std::string::npos)
      << problems;
  EXPECT_EQ(lexicon_->signCount().value(), 0);
}

TEST(StudioSeed, SeedsAnEmptyLexiconOnceWithEveryLibraryShape) {
  TempDir dir;
  Lexicon l = Lexicon::open({.path = dir.file("lex.sqlite")}).value();
  LexiconResult<int> n = seedLexicon(l, testLibrary());
  ASSERT_TRUE(n.ok()) << n.error();
  EXPECT_EQ(n.value(), 2);
  LexiconResult<std::vector<Revision>> s = l.findByGloss({.text = "S"});
  ASSERT_TRUE(s.ok());
  ASSERT_FALSE(s.value().empty());
  EXPECT_EQ(s.value().front().content.dominant.controls, fist());
  EXPECT_EQ(seedLexicon(l, testLibrary()).value(), 0) << "never twice";
  EXPECT_EQ(l.signCount().value(), 2);
}

TEST(StudioServerStart, ATakenPortIsAClearError) {
  TempDir dir;
  Lexicon l = Lexicon::open({.path = dir.file("lex.sqlite")}).value();
  StudioServer first(l, {.port = 0});
  ASSERT_TRUE(first.start().ok());
  StudioServer second(l, {.port = first.port()});
  Status s = second.start();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find(std::to_string(first.port())), std::string::npos) << s.error();
  EXPECT_EQ(first.url(), "http://127.0.0.1:" + std::to_string(first.port()) + "/");
}

}  // namespace
}  // namespace handshape
