// Joint classes and SLPAA comparison (library/classification.h).
#include "handshape/library/classification.h"

#include <gtest/gtest.h>

namespace handshape {
namespace {

HandClassification classesOf(const HandshapeControls& c) {
  return classify(jointAngles(HandModel::standard(), c));
}

TEST(Classify, FingerJointsFollowTheMidpointBoundaries) {
  const ClassificationSettings s;
  HandshapeControls c;
  c.finger(Finger::Index).bend = s.finger_mcp[0] - 0.1;  // just extended
  c.finger(Finger::Middle).bend = s.finger_mcp[0];       // intermediate
  c.finger(Finger::Ring).bend = s.finger_mcp[1];         // flexed
  c.finger(Finger::Pinky).bend = 90 + 100;               // MCP 90, PIP 100 from bend, DIP 0
  const HandClassification k = classesOf(c);
  EXPECT_EQ(k.fingers[0][0], JointClass::Extended);
  EXPECT_EQ(k.fingers[1][0], JointClass::Intermediate);
  EXPECT_EQ(k.fingers[2][0], JointClass::Flexed);
  EXPECT_EQ(k.fingers[3][0], JointClass::Flexed);
  EXPECT_EQ(k.fingers[3][1], JointClass::Flexed);
  EXPECT_EQ(k.fingers[3][2], JointClass::Extended);  // "untucked" F-F-E
}

TEST(Classify, HookBendsTheDipToTwoThirdsOfThePip) {
  HandshapeControls c;
  c.finger(Finger::Index).hook = 76;    // PIP 76 (F), DIP 50.7 (i): a claw, E-F-i
  c.finger(Finger::Middle).hook = 100;  // PIP 100, DIP 66.7: E-F-F
  c.finger(Finger::Ring).hook = 50;     // E-i-i
  const HandClassification k = classesOf(c);
  EXPECT_EQ(k.fingers[0][1], JointClass::Flexed);
  EXPECT_EQ(k.fingers[0][2], JointClass::Intermediate);
  EXPECT_EQ(k.fingers[1][2], JointClass::Flexed);
  EXPECT_EQ(k.fingers[2][1], JointClass::Intermediate);
  EXPECT_EQ(k.fingers[2][2], JointClass::Intermediate);
}

TEST(Classify, ThumbIsOpposedInFrontOfThePalmLateralWhenAbductedElseUnopposed) {
  HandshapeControls c;
  c.thumb = {25, 10, 0, 0};
  EXPECT_EQ(classesOf(c).thumb, ThumbOpposition::Unopposed);
  c.thumb = {85, 0, 0, 0};
  EXPECT_EQ(classesOf(c).thumb, ThumbOpposition::Lateral);
  c.thumb = {30, 100, 20, 20};
  EXPECT_EQ(classesOf(c).thumb, ThumbOpposition::Opposed);
}

TEST(ParseSlpaa, ReadsTheReferenceColumns) {
  const Result<SlpaaTranscription> t =
      parseSlpaa("O/{/i/i", "t,d / t,d ; f2", {"E-E-E", "< i-i-i", "= F-F-F", "= F-F-E"});
  ASSERT_TRUE(t.ok()) << t.error();
  EXPECT_EQ(t.value().opposition, ThumbOpposition::Opposed);
  EXPECT_EQ(t.value().joints[1][0], JointClass::Intermediate);
  EXPECT_EQ(t.value().joints[3][2], JointClass::Extended);
  EXPECT_TRUE(parseSlpaa("O/=/i/i", "none", {"E-E-E", "x E-i-i", "< F-F-E", "= F-F-E"}).ok());
}

TEST(ParseSlpaa, RejectsMalformedColumnsNamingThem) {
  const auto bad_thumb = parseSlpaa("Q/{/i/i", "none", {"E-E-E", "< E-E-E", "= E-E-E", "= E-E-E"});
  ASSERT_FALSE(bad_thumb.ok());
  EXPECT_NE(bad_thumb.error().find("slpaa.thumb"), std::string::npos);
  const auto bad_joint = parseSlpaa("O/{/i/i", "none", {"E-E-E", "< E-X-E", "= E-E-E", "= E-E-E"});
  ASSERT_FALSE(bad_joint.ok());
  EXPECT_NE(bad_joint.error().find("slpaa.middle"), std::string::npos);
  const auto no_relation = parseSlpaa("O/{/i/i", "none", {"E-E-E", "E-E-E", "= E-E-E", "= E-E-E"});
  EXPECT_FALSE(no_relation.ok());
  EXPECT_FALSE(parseSlpaa("O/{/i/i", "", {"E-E-E", "< E-E-E", "= E-E-E", "= E-E-E"}).ok());
}

TEST(CompareWithSlpaa, ComparesThirteenFeaturesAndFindsTheDifference) {
  const SlpaaTranscription t =
      parseSlpaa("L/{/E/E", "none", {"E-E-E", "< F-F-F", "= F-F-F", "= F-F-F"}).value();
  HandshapeControls l;  // an L with the middle finger left straight
  l.thumb = {85, 0, 0, 0};
  for (Finger f : {Finger::Ring, Finger::Pinky}) l.finger(f) = {0, 90, 100};
  const std::vector<FeatureComparison> cmp = compareWithSlpaa(classesOf(l), t);
  ASSERT_EQ(static_cast<int>(cmp.size()), kComparedFeatures);
  std::vector<std::string> differ;
  for (const FeatureComparison& f : cmp)
    if (!f.agrees()) differ.push_back(f.feature);
  EXPECT_EQ(differ, (std::vector<std::string>{"middle.mcp", "middle.pip", "middle.dip"}));
}

}  // namespace
}  // namespace handshape
