// The "handshape-library/1" format (library/library_entry.h).
#include "handshape/library/library_entry.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace handshape {
namespace {

using nlohmann::json;

json minimalEntry() {
  return json::parse(R"({
    "id": "flat", "names": [{"inventory": "common", "name": "flat", "convention": "none"}],
    "description": "A flat hand.",
    "handshape": {"format": "handshape/1", "thumb": {"spread": 25}}})");
}

std::string parseError(const json& entry) {
  const json file = {{"format", "handshape-library/1"}, {"group", "test"}, {"entries", {entry}}};
  const Result<LibraryFile> r = libraryFileFromJson(file);
  return r.ok() ? std::string() : r.error();
}

TEST(LibraryEntry, ParsesAFullEntry) {
  const json e = json::parse(R"({
    "id": "d",
    "names": [{"inventory": "letter", "name": "D"}, {"inventory": "asl-lex", "name": "d"},
              {"inventory": "common", "name": "dee", "convention": "none"}],
    "description": "Index up; middle tip on the thumb tip.",
    "contacts": [{"a": "thumb.tip", "b": "middle.tip"},
                 {"a": {"site": "thumb.distal.pad", "along": [0.5, 1]}, "b": "index.proximal",
                  "gap_mm": [2, 9], "note": "kept apart"}],
    "allowed_overlaps": [{"a": "index.middle", "b": "middle.middle", "max_depth_mm": 3,
                          "reason": "crossed"}],
    "slpaa": {"thumb": "O/{/i/i", "contact": "t,d / t,d ; f2", "index": "E-E-E",
              "middle": "< i-i-i", "ring": "= F-F-F", "pinky": "= F-F-F"},
    "slpaa_disagreements": {"thumb": "because"},
    "solver_controls": ["thumb", "middle.bend"],
    "handshape": {"format": "handshape/1", "name": "D", "middle": {"bend": 45, "hook": 50}}})");
  const Result<LibraryEntry> r = entryFromJson(e, "alphabet");
  ASSERT_TRUE(r.ok()) << r.error();
  const LibraryEntry& d = r.value();
  EXPECT_EQ(d.group, "alphabet");
  EXPECT_EQ(d.nameIn(Inventory::AslLex), "d");
  EXPECT_EQ(d.displayName(), "D");
  EXPECT_EQ(d.names[0].bentConvention(), "none");
  EXPECT_EQ(d.names[1].bentConvention(), "asl-lex");
  ASSERT_EQ(d.contacts.size(), 2u);
  EXPECT_EQ(d.contacts[1].a.from, 0.5);
  EXPECT_EQ(d.contacts[1].min_gap_mm, 2.0);
  EXPECT_EQ(d.allowed_overlaps[0].b, Part::MiddleMiddle);
  EXPECT_EQ(d.slpaa->joints[2][0], JointClass::Flexed);
  EXPECT_EQ(d.solver_controls.size(), 5u);
  EXPECT_EQ(d.handshape.controls.finger(Finger::Middle).hook, 50.0);
  // The canonical JSON reads back to the same entry.
  const Result<LibraryEntry> again = entryFromJson(json::parse(toJson(d).dump()), "alphabet");
  ASSERT_TRUE(again.ok()) << again.error();
  EXPECT_EQ(toJson(again.value()), toJson(d));
  EXPECT_EQ(again.value().handshape.controls, d.handshape.controls);
}

TEST(LibraryEntry, ErrorsNameThePathAndTheProblem) {
  json e = minimalEntry();
  e["colour"] = "red";
  EXPECT_NE(parseError(e).find("entries[0]: entry 'flat'.colour: unknown field"), std::string::npos)
      << parseError(e);

  e = minimalEntry();
  e["contacts"] = json::parse(R"([{"a": "thumb.tipp", "b": "index.tip"}])");
  EXPECT_NE(parseError(e).find("contacts[0].a: unknown contact site 'thumb.tipp'"),
            std::string::npos)
      << parseError(e);

  e = minimalEntry();
  e["contacts"] = json::parse(R"([{"a": "thumb.tip", "b": "index.tip", "gap_mm": [0, 5]}])");
  EXPECT_NE(parseError(e).find("must say why"), std::string::npos) << parseError(e);

  e = minimalEntry();
  e["names"][0].erase("convention");
  EXPECT_NE(parseError(e).find("convention"), std::string::npos) << parseError(e);

  e = minimalEntry();
  e["names"][0] = {{"inventory", "asl-lex"}, {"name", "flat_b"}, {"convention", "slpaa"}};
  EXPECT_NE(parseError(e).find("asl-lex names follow the asl-lex convention"), std::string::npos)
      << parseError(e);

  e = minimalEntry();
  e["same_handshape_as"] = "b";
  e["movement"] = "waves";
  EXPECT_NE(parseError(e).find("takes its handshape from that entry"), std::string::npos);
  e.erase("handshape");
  e.erase("movement");
  EXPECT_NE(parseError(e).find("say what tells it apart"), std::string::npos);

  e = minimalEntry();
  e["handshape"]["hand"] = "left";
  EXPECT_NE(parseError(e).find("right hands"), std::string::npos);

  e = minimalEntry();
  e["handshape"]["index"] = {{"bend", "lots"}};
  EXPECT_NE(parseError(e).find("handshape.index.bend: expected a number"), std::string::npos)
      << parseError(e);

  e = minimalEntry();
  e["id"] = "Flat B";
  EXPECT_NE(parseError(e).find(".id:"), std::string::npos);

  e = minimalEntry();
  e["slpaa_disagreements"] = {{"thumb", "why"}};
  EXPECT_NE(parseError(e).find("without an slpaa transcription"), std::string::npos);
}

TEST(LibraryFile, RejectsOtherFormatsAndBadJson) {
  EXPECT_FALSE(parseLibraryFile(R"({"format": "handshape/1"})").ok());
  const Result<LibraryFile> bad = parseLibraryFile("{\"format\": ");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("invalid JSON at byte"), std::string::npos);
  EXPECT_TRUE(
      parseLibraryFile(R"({"format": "handshape-library/1", "group": "g", "entries": []})").ok());
}

TEST(FormatJson, KeepsSmallObjectsOnOneLineAndReadsBack) {
  const nlohmann::ordered_json j = toJson(entryFromJson(minimalEntry(), "g").value());
  const std::string text = formatJson(j);
  EXPECT_NE(text.find(R"("thumb": {"spread": 25.0, "bend": 0.0, "mcp": 0.0, "ip": 0.0})"),
            std::string::npos)
      << text;
  EXPECT_EQ(nlohmann::ordered_json::parse(text), j);
}

TEST(ParseControlList, ExpandsDigitsAndRejectsUnknownNames) {
  const auto c = parseControlList({"index.hook", "thumb"}).value();
  ASSERT_EQ(c.size(), 5u);
  EXPECT_EQ(c.front(), Control::ThumbSpread);
  EXPECT_EQ(c.back(), Control::IndexHook);
  EXPECT_FALSE(parseControlList({"index.twist"}).ok());
}

}  // namespace
}  // namespace handshape
