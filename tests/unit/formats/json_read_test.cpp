// The JSON-reading toolkit (formats/json_read.h): the messages every reader
// shares.
#include "handshape/formats/json_read.h"

#include <gtest/gtest.h>

namespace handshape {
namespace {

using nlohmann::json;

TEST(JsonRead, AnUnknownMemberIsNamedWithItsPathAndTheKnownOnes) {
  const json v = {{"spread", 1}, {"twist", 2}};
  EXPECT_TRUE(rejectUnknown(v, "thumb", {"spread", "twist"}));
  const Status nested = rejectUnknown(v, "thumb", {"spread", "bend"});
  ASSERT_FALSE(nested);
  EXPECT_EQ(nested.error(), "thumb.twist: unknown field (expected one of spread, bend)");
  const Status top = rejectUnknown(v, "", {"spread"});
  ASSERT_FALSE(top);
  EXPECT_EQ(top.error(), "twist: unknown field (expected one of spread)");
  EXPECT_EQ(firstUnknownKey(v, {"spread"}), std::optional<std::string>("twist"));
  EXPECT_EQ(firstUnknownKey(v, {"spread", "twist"}), std::nullopt);
}

TEST(JsonRead, ANumberMustBeAFiniteNumberAndAbsentLeavesTheDefault) {
  const json v = {{"bend", 30.5}, {"hook", "far"}};
  double bend = 0, hook = 7, spread = 3;
  EXPECT_TRUE(readNumber(v, "bend", "index", &bend));
  EXPECT_EQ(bend, 30.5);
  EXPECT_TRUE(readNumber(v, "spread", "index", &spread));
  EXPECT_EQ(spread, 3.0);
  const Status wrong = readNumber(v, "hook", "index", &hook);
  ASSERT_FALSE(wrong);
  EXPECT_EQ(wrong.error(), "index.hook: expected a number, got string");
  EXPECT_EQ(hook, 7.0);
  const Result<double> big = readFiniteNumber(json(1e308), "gap_mm[0]");
  ASSERT_TRUE(big);
  EXPECT_EQ(big.value(), 1e308);
}

TEST(JsonRead, AStringMemberIsCheckedAndNamed) {
  const json v = {{"note", "ok"}, {"name", 3}};
  std::string note, name = "kept";
  EXPECT_TRUE(readString(v, "note", "entry 'a'", &note));
  EXPECT_EQ(note, "ok");
  const Status wrong = readString(v, "name", "entry 'a'", &name);
  ASSERT_FALSE(wrong);
  EXPECT_EQ(wrong.error(), "entry 'a'.name: expected a string, got number");
  EXPECT_EQ(name, "kept");
}

}  // namespace
}  // namespace handshape
